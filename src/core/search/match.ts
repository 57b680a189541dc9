/**
 * What the search reports of a match: the clip and the times, the root alignment that maps the
 * clip onto the simulation, and the cost split by body group (search.ts finds the match; this
 * file describes it).
 */
import { BODY_COUNT, BODY_FRAME_STRIDE, SUPPORT_BODIES } from '../character/layout.ts';
import { datan2, dcos, dsin } from '../motion/dmath.ts';
import type { SearchDatabase } from './database.ts';
import { BODY_GROUPS } from './weights.ts';
import type { BodyGroup, WeightTables } from './weights.ts';
import { ALIGN_STRIDE, localizeWindow, windowBodyDistances } from './window.ts';

/** Cost of a match split by body group, position and orientation; the parts sum to the distance. */
export type CostBreakdown = Record<BodyGroup, { position: number; orientation: number }>;

export interface SearchMatch {
  clip: number;
  clipName: string;
  /** Time in the clip (s) of the window's first frame: the frame played at the hand-over. */
  clipTime: number;
  /** Hand-over time, seconds after the impact (the query window's first frame). */
  handoverTime: number;
  /**
   * The root alignment mapping the clip onto the simulation: p_sim = Ry(yaw) p_clip + (x, 0, z),
   * yaw in radians about +Y in (-pi, pi], x and z in metres; rotations q_sim = yaw_q * q_clip.
   */
  alignment: { yaw: number; x: number; z: number };
  /** The match's cost: D between the query window and the clip window plus the reach term (weighted metres). */
  distance: number;
  /** D by body group; the groups sum to distance - reach. */
  breakdown: CostBreakdown;
  /** The reach term (reach.ts; 0 for a query without a reach target). */
  reach: number;
  /** Raised support bodies (body indices): the query's and the clip's. */
  support: { query: number; clip: number };
}

/** The query side of a match: its localised hand-over windows and their alignment records. */
export interface QueryWindows {
  /** nq * windowFrames * BODY_FRAME_STRIDE float64s (window.ts localizeWindow). */
  windows: Float64Array;
  /** nq * ALIGN_STRIDE float64s. */
  align: Float64Array;
  /** Support body per hand-over start (0 or 1, index into SUPPORT_BODIES). */
  support: Uint8Array;
  /** Search frame of the first hand-over start, after the impact. */
  first: number;
  tables: WeightTables;
}

/**
 * Describes the match of library window `frame` against hand-over start qi, with reach term
 * `reach`. scratch: windowFrames * BODY_FRAME_STRIDE float64s; dist: 2 * BODY_COUNT. Allocates
 * the result only.
 */
export function describeMatch(db: SearchDatabase, q: QueryWindows, frame: number, qi: number, reach: number, scratch: Float64Array, dist: Float64Array): SearchMatch {
  const L = db.windowFrames;
  const W = L * BODY_FRAME_STRIDE;
  const clip = db.clipOf[frame]!;
  localizeWindow(db.frames, frame, L, db.align, frame * ALIGN_STRIDE, scratch, 0);
  windowBodyDistances(q.windows, qi * W, scratch, 0, L, q.tables.window, dist, 0);
  const qs = q.support[qi]!;
  const cs = db.support[frame]!;
  const k = 2 * qs + cs;
  const breakdown = {} as CostBreakdown;
  for (const g of BODY_GROUPS) breakdown[g] = { position: 0, orientation: 0 };
  let distance = 0;
  for (let b = 0; b < BODY_COUNT; b++) {
    const g = BODY_GROUPS[q.tables.group[k * BODY_COUNT + b]!]!;
    const cp = q.tables.body[k * 2 * BODY_COUNT + b]! * dist[b]!;
    const co = q.tables.body[k * 2 * BODY_COUNT + BODY_COUNT + b]! * dist[BODY_COUNT + b]!;
    breakdown[g].position += cp;
    breakdown[g].orientation += co;
    distance += cp + co;
  }
  distance += reach;
  // Alignment: clip frame -> simulation, from the two first frames' roots.
  const qa = q.align;
  const qo = qi * ALIGN_STRIDE;
  const ca = frame * ALIGN_STRIDE;
  let yaw = datan2(qa[qo + 1]!, qa[qo]!) - datan2(db.align[ca + 1]!, db.align[ca]!);
  if (yaw > Math.PI) yaw -= 2 * Math.PI;
  else if (yaw <= -Math.PI) yaw += 2 * Math.PI;
  const cy = dcos(yaw);
  const sy = dsin(yaw);
  const rx = db.align[ca + 4]!;
  const rz = db.align[ca + 5]!;
  return {
    clip,
    clipName: db.clipNames[clip]!,
    clipTime: (frame - db.clipStart[clip]!) / db.rate,
    handoverTime: (q.first + qi) / db.rate,
    alignment: { yaw, x: qa[qo + 4]! - (cy * rx + sy * rz), z: qa[qo + 5]! - (-sy * rx + cy * rz) },
    distance,
    breakdown,
    reach,
    support: { query: SUPPORT_BODIES[qs]!, clip: SUPPORT_BODIES[cs]! },
  };
}

/** Sums a breakdown (for checks and display). */
export function breakdownTotal(b: CostBreakdown): number {
  let s = 0;
  for (const g of BODY_GROUPS) s += b[g].position + b[g].orientation;
  return s;
}
