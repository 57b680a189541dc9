/**
 * The search query: a simulated trajectory starting at the impact, and the candidate hand-over
 * times (paper section 5): window starts from `earliest` (0.1 s) to `latest` (1.0 s) after the
 * impact, the earliest pushed later to the end of contact, but no later than `contactLimit`
 * (0.25 s).
 */
import { BODY_FRAME_STRIDE, BODY_NAMES, BODY_STRIDE } from '../character/layout.ts';
import type { SearchDatabase } from './database.ts';
import { resampleBodies } from './resample.ts';
import type { SearchWeights } from './weights.ts';
import type { ReachTarget } from './reach.ts';

export interface SearchQuery {
  /**
   * Body transforms of the simulated character, frame-major, BODY_FRAME_STRIDE floats a frame
   * (layout.ts: world positions in metres, world rotations x y z w), frame 0 at the impact.
   * Read only; not kept.
   */
  bodies: Float32Array | Float64Array;
  /** Frame rate of `bodies`, Hz. Resampled to the database's rate when it differs. */
  rate: number;
  /** Seconds after the impact at which the contact ended (0 when it ended at once). */
  contactEndTime?: number;
  /**
   * How far the hit should carry the body, with the term's weight and tolerance (reach.ts): each
   * candidate then costs D plus the reach term. Absent: D alone.
   */
  reach?: ReachTarget;
}

export interface SearchOptions {
  /** Earliest hand-over time, seconds after the impact (default 0.1). */
  earliest: number;
  /** Latest hand-over time, seconds after the impact (default 1.0). */
  latest: number;
  /** The contact pushes the earliest hand-over to contactEndTime, but no later than this (0.25 s). */
  contactLimit: number;
  /** Body and window weights (weights.ts); anything left out takes its default. */
  weights: Partial<SearchWeights>;
  /** How many next-best matches to return besides the best (default 4). */
  alternatives: number;
  /** Two matches in the same clip closer than this in clip time (s) count as one (default 0.5). */
  separation: number;
  /**
   * Alternatives are kept only when their distance is at most this times the best's (default 1.5,
   * >= 1). The search prunes with it, so a smaller band is faster; the best match is exact anyway.
   */
  alternativeBand: number;
}

export const DEFAULT_SEARCH_OPTIONS: SearchOptions = {
  earliest: 0.1,
  latest: 1.0,
  contactLimit: 0.25,
  weights: {},
  alternatives: 4,
  separation: 0.5,
  alternativeBand: 1.5,
};

const E = 'Burst.Search: query';

/** The hand-over start frames of a query, at the database's rate. */
export interface HandoverRange {
  /** First and last start frame (inclusive), search-rate frames after the impact. */
  first: number;
  last: number;
  /** Frames the trajectory must have: last + windowFrames. */
  framesNeeded: number;
}

/** The first search frame (at `rate` Hz, after the impact) at or after a hand-over time `earliest` (s). */
export function firstHandoverFrame(earliest: number, rate: number): number {
  return Math.ceil(earliest * rate - 1e-6);
}

export function handoverRange(db: SearchDatabase, contactEndTime: number, o: SearchOptions): HandoverRange {
  for (const k of ['earliest', 'latest', 'contactLimit', 'separation'] as const) {
    if (!Number.isFinite(o[k]) || o[k] < 0) throw new Error(`${E}: options: ${k} must be a finite number >= 0, got ${o[k]}`);
  }
  if (!Number.isInteger(o.alternatives) || o.alternatives < 0) {
    throw new Error(`${E}: options: alternatives must be a whole number >= 0, got ${o.alternatives}`);
  }
  if (!(o.alternativeBand >= 1) || !Number.isFinite(o.alternativeBand)) {
    throw new Error(`${E}: options: alternativeBand must be a finite number >= 1, got ${o.alternativeBand}`);
  }
  if (!Number.isFinite(contactEndTime) || contactEndTime < 0) {
    throw new Error(`${E}: contactEndTime must be a finite number >= 0 s, got ${contactEndTime}`);
  }
  const earliest = Math.max(o.earliest, Math.min(contactEndTime, o.contactLimit));
  if (earliest > o.latest) {
    throw new Error(`${E}: the earliest hand-over (${earliest.toFixed(3)} s) is after the latest (${o.latest.toFixed(3)} s)`);
  }
  const first = firstHandoverFrame(earliest, db.rate);
  const last = Math.floor(o.latest * db.rate + 1e-6);
  if (last < first) {
    throw new Error(
      `${E}: no search frame (at ${db.rate} Hz) lies between ${earliest.toFixed(3)} s and ${o.latest.toFixed(3)} s`,
    );
  }
  return { first, last, framesNeeded: last + db.windowFrames };
}

/**
 * Checks a query and returns its body frames at the database's rate (the given array itself when
 * the rates agree). Throws `Burst.Search: query: ...` naming the problem and where it is.
 */
export function prepareTrajectory(db: SearchDatabase, query: SearchQuery, range: HandoverRange): Float32Array | Float64Array {
  const { bodies, rate } = query;
  if (!(rate > 0) || !Number.isFinite(rate)) throw new Error(`${E}: rate must be > 0 Hz, got ${rate}`);
  if (bodies.length === 0 || bodies.length % BODY_FRAME_STRIDE !== 0) {
    throw new Error(
      `${E}: bodies: expected a whole number of frames of ${BODY_FRAME_STRIDE} floats, got ${bodies.length} floats`,
    );
  }
  for (let i = 0; i < bodies.length; i++) {
    if (!Number.isFinite(bodies[i]!)) {
      const f = Math.floor(i / BODY_FRAME_STRIDE);
      const b = Math.floor((i % BODY_FRAME_STRIDE) / BODY_STRIDE);
      throw new Error(`${E}: frame ${f}, body ${b} (${BODY_NAMES[b]}): ${bodies[i]} is not a finite number`);
    }
  }
  const frames = bodies.length / BODY_FRAME_STRIDE;
  let out: Float32Array | Float64Array = bodies;
  let have = frames;
  if (Math.abs(rate - db.rate) > 1e-9) {
    const src = bodies instanceof Float32Array ? bodies : Float32Array.from(bodies);
    out = resampleBodies(src, frames, rate, db.rate);
    have = out.length / BODY_FRAME_STRIDE;
  }
  if (have < range.framesNeeded) {
    const need = range.framesNeeded;
    throw new Error(
      `${E}: the trajectory is too short: ${have} frames at ${db.rate} Hz (${((have - 1) / db.rate).toFixed(3)} s after the impact); ` +
        `the last hand-over (${(range.last / db.rate).toFixed(3)} s) plus a ${db.windowFrames}-frame window needs ${need} frames ` +
        `(${((need - 1) / db.rate).toFixed(3)} s)`,
    );
  }
  return out;
}
