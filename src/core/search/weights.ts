/**
 * The weights of the paper's window distance D(W1, W2) (section 3), as data with documented
 * defaults. Every weight can be changed per query (SearchWeights), except the window length, which
 * the search database is built for.
 *
 * D(Q, C) = sum_i w_i sum_b ( wp_b |p_b(Q_i) - p_b(C_i)| + wo_b angle(q_b(Q_i), q_b(C_i)) )
 *
 * with positions in metres and angles in radians, both windows expressed relative to their own
 * first frame's root (see window.ts), so D is in "weighted metres". The support body (a foot)
 * nearest the centre of mass at the first frame of a window gets wp = max(supportPosition, its own)
 * and wo = max(supportOrientation, its own) for that whole window, for BOTH windows:
 * the query's support foot and the candidate's support foot are each raised (one foot when they
 * agree, both when they differ), so that a candidate standing on the other foot pays for it.
 */
import { BODY_COUNT, SUPPORT_BODIES } from '../character/layout.ts';

/** Body groups of the cost breakdown. "support" holds the raised support bodies of a match. */
export const BODY_GROUPS = ['trunk', 'head', 'arms', 'legs', 'support'] as const;
export type BodyGroup = (typeof BODY_GROUPS)[number];
export const GROUP_COUNT = BODY_GROUPS.length;

/** The group index of each body (BODY_NAMES order) when it is not a raised support body. */
export const BODY_GROUP_OF: readonly number[] = [0, 0, 0, 1, 2, 2, 2, 2, 2, 2, 3, 3, 3, 3, 3, 3];
export const SUPPORT_GROUP = 4;

/**
 * Default position weights per body (per metre): trunk high (pelvis 4, abdomen 3, chest 3), head
 * 1, limbs low (upper arms 0.5, forearms 0.3, hands 0.2, thighs 1, shins 0.6, feet 0.4).
 */
export const DEFAULT_POSITION_WEIGHTS: readonly number[] = [
  4, 3, 3, 1, 0.5, 0.3, 0.2, 0.5, 0.3, 0.2, 1, 0.6, 0.4, 1, 0.6, 0.4,
];

/**
 * Default orientation weights per body (per radian): about a third of the position weight, so a
 * 0.1 rad error on the pelvis costs like a 3 cm error of its position.
 */
export const DEFAULT_ORIENTATION_WEIGHTS: readonly number[] = [
  1.2, 1, 1, 0.3, 0.15, 0.1, 0.05, 0.15, 0.1, 0.05, 0.3, 0.2, 0.12, 0.3, 0.2, 0.12,
];

/** Default weights of the raised support body (per metre, per radian). */
export const DEFAULT_SUPPORT_POSITION = 4;
export const DEFAULT_SUPPORT_ORIENTATION = 0.5;

/** Default window: 10 frames at 30 Hz (0.333 s), with a floor of 0.02 on the quadratic. */
export const DEFAULT_WINDOW_FRAMES = 10;
export const DEFAULT_WINDOW_FLOOR = 0.02;

/**
 * The paper's quadratic window weight, highest at the first frame and falling:
 * w_i = ((1 - i / L)^2 + floor) / sum_j ((1 - j / L)^2 + floor), i = 0 .. L-1, summing to 1.
 * The floor keeps the last frames counting a little (and every w_i > 0, which the search's bounds
 * need). For L = 10 and floor 0.02, w_0 = 0.246 and w_9 = 0.0074.
 */
export function quadraticWindowWeights(frames: number, floor = DEFAULT_WINDOW_FLOOR): Float64Array {
  if (!Number.isInteger(frames) || frames < 1) {
    throw new Error(`Burst.Search: window: expected a whole number of frames >= 1, got ${frames}`);
  }
  if (!(floor >= 0) || !Number.isFinite(floor)) {
    throw new Error(`Burst.Search: window: floor must be a finite number >= 0, got ${floor}`);
  }
  const w = new Float64Array(frames);
  let sum = 0;
  for (let i = 0; i < frames; i++) {
    const r = 1 - i / frames;
    w[i] = r * r + floor;
    sum += w[i]!;
  }
  for (let i = 0; i < frames; i++) w[i]! /= sum;
  return w;
}

/** The weights a query may change; anything left out takes its default. */
export interface SearchWeights {
  /** BODY_COUNT weights per metre, BODY_NAMES order. */
  position: ArrayLike<number>;
  /** BODY_COUNT weights per radian, BODY_NAMES order. */
  orientation: ArrayLike<number>;
  /** Position weight of a raised support body (per metre). */
  supportPosition: number;
  /** Orientation weight of a raised support body (per radian). */
  supportOrientation: number;
  /**
   * Window weights, one per window frame (the database's window length); null for the database's
   * own quadratic weights. Each >= 0.
   */
  window: ArrayLike<number> | null;
}

export function defaultWeights(): SearchWeights {
  return {
    position: DEFAULT_POSITION_WEIGHTS,
    orientation: DEFAULT_ORIENTATION_WEIGHTS,
    supportPosition: DEFAULT_SUPPORT_POSITION,
    supportOrientation: DEFAULT_SUPPORT_ORIENTATION,
    window: null,
  };
}

function checkWeight(v: unknown, where: string): number {
  if (typeof v !== 'number' || !Number.isFinite(v) || v < 0) {
    throw new Error(`Burst.Search: weights: ${where}: expected a finite number >= 0, got ${String(v)}`);
  }
  return v;
}

/**
 * Per-body weight tables for the four (query support, candidate support) combinations: table
 * k = 2 * querySupport + candidateSupport (0 or 1, index into SUPPORT_BODIES) holds BODY_COUNT
 * position weights then BODY_COUNT orientation weights; `group` the matching breakdown group per
 * body. Built once per query; the kernel reads a table with no allocation.
 */
export interface WeightTables {
  /** 4 * 2 * BODY_COUNT floats. */
  body: Float64Array;
  /** 4 * BODY_COUNT group indices. */
  group: Uint8Array;
  window: Float64Array;
}

export function buildWeightTables(
  weights: Partial<SearchWeights> | undefined,
  databaseWindow: Float64Array,
): WeightTables {
  const w = { ...defaultWeights(), ...(weights ?? {}) };
  if (w.position.length !== BODY_COUNT) {
    throw new Error(`Burst.Search: weights: position: expected ${BODY_COUNT} values, got ${w.position.length}`);
  }
  if (w.orientation.length !== BODY_COUNT) {
    throw new Error(
      `Burst.Search: weights: orientation: expected ${BODY_COUNT} values, got ${w.orientation.length}`,
    );
  }
  const sp = checkWeight(w.supportPosition, 'supportPosition');
  const so = checkWeight(w.supportOrientation, 'supportOrientation');
  const body = new Float64Array(4 * 2 * BODY_COUNT);
  const group = new Uint8Array(4 * BODY_COUNT);
  for (let k = 0; k < 4; k++) {
    const qsup = SUPPORT_BODIES[k >> 1]!;
    const csup = SUPPORT_BODIES[k & 1]!;
    for (let b = 0; b < BODY_COUNT; b++) {
      const raised = b === qsup || b === csup;
      const bp = checkWeight(w.position[b], `position[${b}]`);
      const bo = checkWeight(w.orientation[b], `orientation[${b}]`);
      // Raising never lowers a weight: the search's lower bounds rely on it.
      body[k * 2 * BODY_COUNT + b] = raised ? Math.max(sp, bp) : bp;
      body[k * 2 * BODY_COUNT + BODY_COUNT + b] = raised ? Math.max(so, bo) : bo;
      group[k * BODY_COUNT + b] = raised ? SUPPORT_GROUP : BODY_GROUP_OF[b]!;
    }
  }
  let window = databaseWindow;
  if (w.window !== null && w.window !== undefined) {
    if (w.window.length !== databaseWindow.length) {
      throw new Error(
        `Burst.Search: weights: window: expected ${databaseWindow.length} values (the database's window), got ${w.window.length}`,
      );
    }
    window = new Float64Array(databaseWindow.length);
    for (let i = 0; i < window.length; i++) window[i] = checkWeight(w.window[i], `window[${i}]`);
  }
  return { body, group, window };
}
