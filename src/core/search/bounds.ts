/**
 * The search's cheap lower bounds on D and its small bookkeeping: the pivot (triangle inequality)
 * bound per hand-over start, the block bound over a block of starts, and the list of the lowest
 * bounds used to seed the search. See search.ts for how they combine, pivots.ts for the tables.
 * Nothing here allocates.
 */

/**
 * Slack (weighted metres) taken off every lower bound, so that rounding can never prune the true
 * best: float64 rounding through acos near 1 (~4e-8 rad a term) and the kernel's polynomial acos
 * (within 4.4e-8 rad, window.ts) let computed D's breach the triangle inequality by at most about
 * 1e-7 rad per unit of orientation weight, and a bound combines four D's. boundSlack gives
 * BOUND_SLACK plus 1e-6 per unit of the largest orientation-weight sum, far below any meaningful
 * difference between matches.
 */
export const BOUND_SLACK = 1e-5;

/** The slack for a query's weight tables (weights.ts) and window-weight ratio. */
export function boundSlack(body: Float64Array, ratio: number): number {
  let most = 0;
  for (let k = 0; k < 4; k++) {
    let sum = 0;
    for (let b = 16; b < 32; b++) sum += body[k * 32 + b]!;
    if (sum > most) most = sum;
  }
  return BOUND_SLACK + 1e-6 * most * Math.max(1, ratio);
}

/**
 * Seeding by the per-component block bound: every COMPONENT_SEED_STRIDE-th cluster is bounded per
 * block of starts, and every start of the COMPONENT_SEED_COUNT lowest (cluster, block) pairs
 * evaluated in full.
 */
export const COMPONENT_SEED_STRIDE = 8;
export const COMPONENT_SEED_COUNT = 24;
/** At most about this many clusters are bounded for the seeds (a wider stride in a large library). */
export const COMPONENT_SEED_CLUSTERS = 256;

/**
 * max over pivots of the triangle-inequality bound |D(Q, P) - D(P, U)| (with the window-weight
 * ratios rmax and rmin, see pivots.ts), taking pivots in `order`, and returning as soon as the
 * bound exceeds `stop`. Shrunk by a relative 1e-9 for rounding.
 */
export function pivotBound(
  QP: Float64Array,
  qo: number,
  PU: Float64Array,
  po: number,
  np: number,
  order: Int32Array,
  rmax: number,
  rmin: number,
  stop: number,
): number {
  let m = 0;
  for (let k = 0; k < np; k++) {
    const j = order[qo + k]!;
    const a = QP[qo + j]!;
    const d = PU[po + j]!;
    const v1 = a - rmax * d;
    const v2 = rmin * d - a;
    if (v1 > m) m = v1;
    if (v2 > m) m = v2;
    if (m * (1 - 1e-9) > stop) break;
  }
  return m * (1 - 1e-9);
}

/** Hand-over starts per block of the block bounds. */
export const BLOCK = 7;

/**
 * Lower bound on D from any hand-over window of block g to any window of cluster u: for each
 * query foot present in the block, the largest distance of a pivot's D(P, U) from the block's
 * interval of D(Q, P), minus the cluster's radius; the smaller over the feet. Infinity when the
 * block is empty. With a finite `cut`, it may return early any value known to be <= cut, or one
 * known to be > cut; with cut = Infinity it returns the bound itself.
 */
export function blockBound(
  IV: Float64Array,
  g: number,
  np: number,
  PU: Float64Array,
  K: number,
  u: number,
  r0: number,
  r1: number,
  rmax: number,
  rmin: number,
  cut: number,
): number {
  let best = Infinity;
  for (let s = 0; s < 2; s++) {
    const o = ((g * 2 + s) * 2) * np;
    if (IV[o]! === Infinity) continue;
    const r = s === 0 ? r0 : r1;
    const po = (s * K + u) * np;
    let m = 0;
    for (let j = 0; j < np; j++) {
      const d = PU[po + j]!;
      const v1 = IV[o + j]! - rmax * d;
      const v2 = rmin * d - IV[o + np + j]!;
      if (v1 > m) m = v1;
      if (v2 > m) m = v2;
      if (m * (1 - 1e-9) - r > cut) break;
    }
    const lb = m * (1 - 1e-9) - r;
    if (lb < best) best = lb;
    // Only whether the bound passes a finite cut-off matters then; with Infinity, the exact min.
    if (best <= cut && cut < Infinity) return best;
  }
  return best;
}

/** The `cap` lowest (value, item) pairs offered, unordered except for tracking the worst. */
export class LowestFew {
  value = new Float64Array(0);
  item = new Int32Array(0);
  n = 0;
  cap = 0;
  private worst = 0;
  reset(cap: number): void {
    if (this.value.length < cap) {
      this.value = new Float64Array(cap);
      this.item = new Int32Array(cap);
    }
    this.cap = cap;
    this.n = 0;
  }
  offer(v: number, item: number): void {
    if (this.n < this.cap) {
      this.value[this.n] = v;
      this.item[this.n] = item;
      this.n++;
      if (this.n === this.cap) this.findWorst();
      return;
    }
    if (v >= this.value[this.worst]!) return;
    this.value[this.worst] = v;
    this.item[this.worst] = item;
    this.findWorst();
  }
  /** The value an offer must be below to enter: the worst kept once full, else Infinity. */
  bar(): number {
    return this.n < this.cap ? Infinity : this.value[this.worst]!;
  }
  private findWorst(): void {
    let w = 0;
    for (let k = 1; k < this.n; k++) if (this.value[k]! > this.value[w]!) w = k;
    this.worst = w;
  }
}


/** Consecutive clusters per group of the group bound. */
export const GROUP = 16;

/**
 * Fills the group tables: for group g and query foot s, at (g * 2 + s) * (2 * np + 1): np lows and
 * np highs of the pivots' D(P, U) over the group's clusters, then the largest weighted radius.
 */
export function buildGroupTables(PU: Float64Array, RW: Float64Array, K: number, np: number, out: Float64Array): void {
  const ng = Math.ceil(K / GROUP);
  const rec = 2 * np + 1;
  for (let g = 0; g < ng; g++) {
    const u0 = g * GROUP;
    const u1 = Math.min(K, u0 + GROUP);
    for (let s = 0; s < 2; s++) {
      const o = (g * 2 + s) * rec;
      for (let j = 0; j < np; j++) {
        out[o + j] = Infinity;
        out[o + np + j] = -Infinity;
      }
      let r = 0;
      for (let u = u0; u < u1; u++) {
        const po = (s * K + u) * np;
        for (let j = 0; j < np; j++) {
          const d = PU[po + j]!;
          if (d < out[o + j]!) out[o + j] = d;
          if (d > out[o + np + j]!) out[o + np + j] = d;
        }
        if (RW[s * K + u]! > r) r = RW[s * K + u]!;
      }
      out[o + 2 * np] = r;
    }
  }
}

/**
 * Lower bound on D from any hand-over window (the all-starts intervals of D(Q, P), block nb of IV)
 * to any window of any cluster of group g: per query foot present, the largest gap between a
 * pivot's interval of D(Q, P) and its interval of D(P, U) over the group, minus the group's
 * largest radius; the smaller over the feet. May return early once the answer is known to be
 * <= cut.
 */
export function groupBound(
  IV: Float64Array,
  nb: number,
  np: number,
  GT: Float64Array,
  g: number,
  rmax: number,
  rmin: number,
  rscale: number,
  slack: number,
  cut: number,
): number {
  let best = Infinity;
  const rec = 2 * np + 1;
  for (let s = 0; s < 2; s++) {
    const o = ((nb * 2 + s) * 2) * np;
    if (IV[o]! === Infinity) continue;
    const go = (g * 2 + s) * rec;
    const r = GT[go + 2 * np]! * rscale + slack;
    let m = 0;
    for (let j = 0; j < np; j++) {
      const v1 = IV[o + j]! - rmax * GT[go + np + j]!;
      const v2 = rmin * GT[go + j]! - IV[o + np + j]!;
      if (v1 > m) m = v1;
      if (v2 > m) m = v2;
    }
    const lb = m * (1 - 1e-9) - r;
    if (lb < best) best = lb;
    if (best <= cut) return best;
  }
  return best;
}

/**
 * The per-component pivot bound: D is a weighted sum of 2 * BODY_COUNT component distances (per
 * body, position and orientation, each summed over the window with the database's window weights:
 * pivots.ts `unit`), and each component is a metric of its own, so
 *   D(Q, U) >= sum_c w_c max_j |d_c(Q, P_j) - d_c(P_j, U)|,
 * far tighter than the bound on the sum (on the recorded pipeline queries it is ~0.8 of D and
 * prunes ~97% of the pairs, against ~67% for pivotBound). QU holds the query window's unit
 * component distances to every pivot at qo (32 * np float64s, component-major: the np pivots of
 * component c at qo + c * np), unit the kept window's at uo, the same way (pivots.ts). Components go in `comp` order with weights `wc` (largest first), stopping once
 * the sum passes `stop`. Shrunk by a relative 1e-9 for rounding; the caller takes off the slack.
 * Each component's max_j |...| (unit, unweighted) goes to mOut[c]: all 32 when the bound stays
 * at most `stop`, for the kernel's bound on the terms it has not summed yet (window.ts bodyMajorCost).
 */
export function componentBound(
  QU: Float64Array,
  qo: number,
  unit: Float64Array,
  uo: number,
  np: number,
  comp: Int32Array,
  wc: Float64Array,
  stop: number,
  mOut: Float64Array,
): number {
  let sum = 0;
  for (let k = 0; k < 32; k++) {
    const cc = comp[k]!;
    const c = cc * np;
    const a = qo + c;
    const b = uo + c;
    let m = 0;
    for (let j = 0; j < np; j++) {
      const v = QU[a + j]! - unit[b + j]!;
      if (v > m) m = v;
      else if (-v > m) m = -v;
    }
    mOut[cc] = m;
    sum += wc[k]! * m;
    if (sum * (1 - 1e-9) > stop) break;
  }
  return sum * (1 - 1e-9);
}

/**
 * Fills the component order of a lower-bound table (weights.ts layout, at `to`): comp lists the
 * 32 components by decreasing expected contribution w_c * scale_c (scale: the mean unit distance
 * of the component, term-order.ts componentScale), wc their weights (ties by component index), so
 * the bounds pass the cut-off after few components. Allocates nothing.
 */
export function fillComponentOrder(table: Float64Array, to: number, scale: Float64Array, comp: Int32Array, wc: Float64Array, key: Float64Array): void {
  for (let c = 0; c < 32; c++) {
    const w = table[to + c]!;
    const v = w * scale[c]!;
    let k = c;
    while (k > 0 && key[k - 1]! < v) {
      key[k] = key[k - 1]!;
      wc[k] = wc[k - 1]!;
      comp[k] = comp[k - 1]!;
      k--;
    }
    key[k] = v;
    wc[k] = w;
    comp[k] = c;
  }
}

/**
 * componentBound for a block of hand-over starts at once: CI at o holds, per component and pivot,
 * the lowest (at o + c * np + j) and highest (at o + 32 * np + c * np + j) unit component distance
 * of the block's query windows to the pivot; the bound is sum_c w_c max_j (distance from
 * d_c(P_j, U) to that interval), a lower bound for every start of the block. Shrunk like
 * componentBound.
 */
export function componentBlockBound(
  CI: Float64Array,
  o: number,
  unit: Float64Array,
  uo: number,
  np: number,
  comp: Int32Array,
  wc: Float64Array,
  stop: number,
): number {
  let sum = 0;
  const ho = o + 32 * np;
  for (let k = 0; k < 32; k++) {
    const c = comp[k]! * np;
    let m = 0;
    for (let j = 0; j < np; j++) {
      const d = unit[uo + c + j]!;
      const v1 = CI[o + c + j]! - d;
      const v2 = d - CI[ho + c + j]!;
      if (v1 > m) m = v1;
      if (v2 > m) m = v2;
    }
    sum += wc[k]! * m;
    if (sum * (1 - 1e-9) > stop) break;
  }
  return sum * (1 - 1e-9);
}
