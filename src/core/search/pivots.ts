/**
 * Pivot windows for exact lower bounds on D (the LAESA idea): a few kept windows spread over the
 * library, with the per-body window distance of every pivot to every cluster's kept
 * window stored at build time. Since D is a metric for fixed weights, for a query window Q, pivot P
 * and kept window U:  D(Q, U) >= |D(Q, P) - D(P, U)|.  The search computes D(Q, P) once per query
 * and hand-over start, so bounding a (cluster, start) pair costs a few subtractions instead of
 * evaluating D.
 *
 * Layout: `unit` holds clusterCount * 2 * BODY_COUNT * count float64s: for cluster u and
 * component c (the BODY_COUNT position then BODY_COUNT orientation distances with unit body weights
 * and the database's window weights, window.ts windowBodyDistances), the count pivots' values at
 * (u * 2 * BODY_COUNT + c) * count, contiguous for the search's per-component bound. `defaults` holds the same weighted by
 * the two default lower-bound tables (query foot 0 or 1 raised): 2 * clusterCount * count.
 */
import { BODY_COUNT, BODY_FRAME_STRIDE } from '../character/layout.ts';
import { buildWeightTables } from './weights.ts';
import type { WeightTables } from './weights.ts';
import { ALIGN_STRIDE, localizeWindow, windowBodyDistances } from './window.ts';

export interface PivotIndex {
  count: number;
  /** Window start frame of each pivot. */
  start: Int32Array;
  /** The pivots' localised windows (window.ts), count * windowFrames * BODY_FRAME_STRIDE float64s. */
  windows: Float64Array;
  unit: Float64Array;
  defaults: Float64Array;
}

interface Frames {
  frames: Float32Array;
  align: Float64Array;
  windowFrames: number;
  window: Float64Array;
  clusterStart: Int32Array;
  clusterCount: number;
}

export const B2 = 2 * BODY_COUNT;
if (B2 !== 32) throw new Error('Burst.Search: pivots.ts: the body count changed; update the literal 32');

/** Pivot selection runs over at most this many kept windows (evenly strided). */
const SELECT_MAX = 1500;
/** Each next pivot sits at this quantile of the candidates' distances to their nearest pivot. */
const PIVOT_QUANTILE = 0.7;

/**
 * Chooses `count` pivots among the kept windows (a strided subset; each next pivot at the 70th
 * percentile of distance to the pivots so far: on the paper-size library this left a third to a
 * half fewer pairs to evaluate than farthest-point order) and fills the distance tables (one pass
 * over the clusters, localising each kept window once).
 */
export function buildPivots(db: Frames, count: number): PivotIndex {
  const K = db.clusterCount;
  const L = db.windowFrames;
  const W = L * BODY_FRAME_STRIDE;
  const tables = buildWeightTables(undefined, db.window);
  // Selection under the defaults with both feet raised (table 1).
  const sel = 1 * B2;
  const stride = Math.max(1, Math.ceil(K / SELECT_MAX));
  const cand: number[] = [];
  for (let u = 0; u < K; u += stride) cand.push(u);
  let n = Math.min(count, cand.length);
  const C = new Float64Array(cand.length * W);
  for (let k = 0; k < cand.length; k++) {
    const us = db.clusterStart[cand[k]!]!;
    localizeWindow(db.frames, us, L, db.align, us * ALIGN_STRIDE, C, k * W);
  }
  const dist = new Float64Array(B2);
  const minD = new Float64Array(cand.length).fill(Infinity);
  const start = new Int32Array(n);
  const windows = new Float64Array(n * W);
  const rank = new Int32Array(cand.length);
  let next = 0;
  for (let j = 0; j < n; j++) {
    start[j] = db.clusterStart[cand[next]!]!;
    windows.set(C.subarray(next * W, (next + 1) * W), j * W);
    let live = 0;
    for (let k = 0; k < cand.length; k++) {
      windowBodyDistances(windows, j * W, C, k * W, L, db.window, dist, 0);
      let d = 0;
      for (let b = 0; b < B2; b++) d += tables.body[sel + b]! * dist[b]!;
      if (d < minD[k]!) minD[k] = d;
      if (minD[k]! > 0) rank[live++] = k;
    }
    if (live === 0) {
      // Every candidate coincides with a pivot: no more are useful.
      n = j + 1;
      break;
    }
    // Next: the candidate at the PIVOT_QUANTILE of distance to its nearest pivot. Spread out, but
    // not the outliers that pure farthest-point picks (a pose far from everything bounds nothing).
    const sub = rank.subarray(0, live).sort((a, b) => minD[a]! - minD[b]! || a - b);
    next = sub[Math.floor(PIVOT_QUANTILE * (live - 1))]!;
  }
  const unit = new Float64Array(K * n * B2);
  const U = new Float64Array(W);
  const chosen = windows.subarray(0, n * W);
  for (let u = 0; u < K; u++) {
    const us = db.clusterStart[u]!;
    localizeWindow(db.frames, us, L, db.align, us * ALIGN_STRIDE, U, 0);
    for (let j = 0; j < n; j++) {
      windowBodyDistances(chosen, j * W, U, 0, L, db.window, dist, 0);
      for (let c = 0; c < B2; c++) unit[(u * B2 + c) * n + j] = dist[c]!;
    }
  }
  const index: PivotIndex = {
    count: n,
    start: start.slice(0, n),
    windows: chosen.slice(),
    unit,
    defaults: new Float64Array(2 * K * n),
  };
  weightPivots(index, K, tables, index.defaults);
  return index;
}

/**
 * Weighs the unit pivot distances by the two lower-bound tables of `tables` (query foot 0 or 1
 * raised, tables 0 and 3) into out (2 * clusterCount * count float64s: foot-major).
 */
export function weightPivots(index: PivotIndex, clusterCount: number, tables: WeightTables, out: Float64Array): void {
  const n = index.count;
  const T = tables.body;
  const unit = index.unit;
  for (let s = 0; s < 2; s++) {
    const to = 3 * s * 32;
    const base = s * clusterCount * n;
    for (let u = 0; u < clusterCount; u++) {
      for (let j = 0; j < n; j++) {
        let d = 0;
        for (let c = 0; c < 32; c++) d += T[to + c]! * unit[(u * 32 + c) * n + j]!;
        out[base + u * n + j] = d;
      }
    }
  }
}

/**
 * Weighs cluster radii (clusterCount * 2 * BODY_COUNT, database.ts) by the two lower-bound tables
 * (query foot 0 or 1 raised: tables 0 and 3) into out (2 * clusterCount: foot-major).
 */
export function weightRadii(rad: Float64Array, K: number, T: Float64Array, out: Float64Array): void {
  for (let s = 0; s < 2; s++) {
    const to = 3 * s * 32;
    for (let u = 0; u < K; u++) {
      let r = 0;
      for (let b = 0; b < 32; b++) r += T[to + b]! * rad[u * 32 + b]!;
      out[s * K + u] = r;
    }
  }
}
