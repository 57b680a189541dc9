/**
 * The motion search (paper section 3): finds the library window, and the hand-over time after the
 * impact, that best matches a simulated trajectory under the window distance D (window.ts).
 *
 * The fast path is EXACT: it returns the same best match as the brute force over every window
 * (every library frame with a whole window left as a start, every hand-over start). It walks the
 * unique-frame clusters (database.ts); for each hand-over start it computes D to the cluster's
 * kept window with the query's support foot raised only, and subtracts the cluster's radius
 * (per body, weighted by the query's weights). By the triangle inequality (positions and geodesic
 * angles are metrics, and raising the candidate's foot only adds cost) this bounds D from below
 * for every window of the cluster; only clusters whose bound does not exceed the current cut-off
 * (the worst of the best few kept) have their windows evaluated. Every evaluation of D stops as
 * soon as its partial sum passes the cut-off; the quadratic window weight front-loads the cost,
 * so most stop after one or two frames. Windows are localised once and compared with every
 * hand-over start; nothing is allocated per window.
 */
import { BODY_COUNT, BODY_FRAME_STRIDE, SUPPORT_BODIES } from '../character/layout.ts';
import type { SearchDatabase } from './database.ts';
import { supportOfFrames } from './database.ts';
import { DEFAULT_SEARCH_OPTIONS, handoverRange, prepareTrajectory } from './query.ts';
import type { SearchOptions, SearchQuery } from './query.ts';
import { BODY_GROUPS, buildWeightTables } from './weights.ts';
import type { BodyGroup, WeightTables } from './weights.ts';
import { weightPivots, weightRadii } from './pivots.ts';
import { ALIGN_STRIDE, alignmentOf, firstFrameCost, localizeWindow, restCost, windowBodyDistances, windowCost } from './window.ts';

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
  /** D between the query window and the clip window (weighted metres). */
  distance: number;
  breakdown: CostBreakdown;
  /** Raised support bodies (body indices): the query's and the clip's. */
  support: { query: number; clip: number };
}

export interface SearchStats {
  handoverStarts: number;
  /** Windows times hand-over starts: the pairs the brute force evaluates in full. */
  pairs: number;
  /** Calls of the D kernel (each possibly stopped early). */
  evaluations: number;
  /** Of which: kept windows of clusters (with the cluster bound), and windows of expanded clusters. */
  keptEvaluations: number;
  memberEvaluations: number;
  /** Per-start pivot bounds computed (after the block bounds). */
  pivotBounds: number;
  clustersExpanded: number;
  clusters: number;
}

export interface SearchResult {
  best: SearchMatch;
  /**
   * The next best matches, best first: distinct clips, or clip times at least `separation` apart,
   * each with a distance at most `alternativeBand` times the best's.
   */
  alternatives: SearchMatch[];
  stats: SearchStats;
}

interface Prepared {
  nq: number;
  first: number;
  tables: WeightTables;
  qSupport: Uint8Array;
  /** Max and min over window frames of query window weight / database window weight. */
  ratio: number;
  ratioMin: number;
  /** True when the body weights are the defaults (the pivot tables are then precomputed). */
  defaultBodyWeights: boolean;
}

/**
 * Absolute slack (weighted metres) taken off every lower bound: acos near 1 turns float64
 * rounding into ~4e-8 rad per term, so computed D's can breach the triangle inequality by ~1e-6
 * at most. Far below any meaningful difference between matches.
 */
const BOUND_SLACK = 1e-5;

/** Seeding: every SEED_STRIDE-th cluster is bounded, and the SEED_COUNT lowest pairs evaluated. */
const SEED_STRIDE = 32;
const SEED_COUNT = 16;

/**
 * max over pivots of the triangle-inequality bound |D(Q, P) - D(P, U)| (with the window-weight
 * ratios rmax and rmin, see pivots.ts), taking pivots in `order`, and returning as soon as the
 * bound exceeds `stop`. Shrunk by a relative 1e-9 for rounding.
 */
function pivotBound(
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

function rmaxOf(p: Prepared): number {
  return p.ratio;
}

/** Hand-over starts per block of the block bounds. */
const BLOCK = 7;

/**
 * Lower bound on D from any hand-over window of block g to any window of cluster u: for each
 * query foot present in the block, the largest distance of a pivot's D(P, U) from the block's
 * interval of D(Q, P), minus the cluster's radius; the smaller over the feet. Infinity when the
 * block is empty.
 */
function blockBound(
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
    if (best <= cut) return best;
  }
  return best;
}

/** The `cap` lowest (value, item) pairs offered, unordered except for tracking the worst. */
class LowestFew {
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
  private findWorst(): void {
    let w = 0;
    for (let k = 1; k < this.n; k++) if (this.value[k]! > this.value[w]!) w = k;
    this.worst = w;
  }
}

/**
 * A searcher over one database: holds the scratch buffers, so repeated queries allocate only the
 * result objects. Not re-entrant (one query at a time per searcher).
 */
export class MotionSearcher {
  readonly db: SearchDatabase;
  private qWin = new Float64Array(0);
  private qAlign = new Float64Array(0);
  private qSupport = new Uint8Array(0);
  private readonly repWin: Float64Array;
  private readonly memWin: Float64Array;
  private readonly dist = new Float64Array(2 * BODY_COUNT);
  // The best few: parallel arrays, sorted by cost.
  private topCost = new Float64Array(0);
  private topFrame = new Int32Array(0);
  private topQ = new Int32Array(0);
  private topN = 0;
  private topCap = 0;
  private separationFrames = 0;
  private band = 1;
  private evaluations = 0;
  private keptEvaluations = 0;
  private memberEvaluations = 0;
  private bounds = 0;
  private buffers: Partial<Record<'qp' | 'pu' | 'iv' | 'rw', Float64Array>> = {};
  private mark = new Uint8Array(0);
  private orderBuf = new Int32Array(0);
  private readonly seeds = new LowestFew();

  constructor(db: SearchDatabase) {
    this.db = db;
    this.repWin = new Float64Array(db.windowFrames * BODY_FRAME_STRIDE);
    this.memWin = new Float64Array(db.windowFrames * BODY_FRAME_STRIDE);
  }

  /** The exact fast search (see the file comment). */
  search(query: SearchQuery, options: Partial<SearchOptions> = {}): SearchResult {
    const o = { ...DEFAULT_SEARCH_OPTIONS, ...options };
    const p = this.prepare(query, o);
    const db = this.db;
    const L = db.windowFrames;
    const W = L * 112;
    const T = p.tables.body;
    const win = p.tables.window;
    const qWin = this.qWin;
    const qSup = p.qSupport;
    const nq = p.nq;
    const K = db.clusterCount;
    const piv = db.pivots;
    const np = piv.count;
    // Weighted cluster radii per query foot (precomputed for the default weights).
    let RW = db.clusterRadiusDefault;
    if (!p.defaultBodyWeights) {
      RW = this.scratch('rw', 2 * K);
      weightRadii(db.clusterRadius, K, T, RW);
    }
    const rscale = rmaxOf(p) * (1 + 1e-9);

    // D from every hand-over window to every pivot, with the query foot's lower-bound table.
    const QP = this.scratch('qp', nq * np);
    for (let qi = 0; qi < nq; qi++) {
      const to = 3 * qSup[qi]! * 32;
      for (let j = 0; j < np; j++) QP[qi * np + j] = windowCost(qWin, qi * W, piv.windows, j * W, L, win, T, to, Infinity);
    }
    this.evaluations += nq * np;
    let PU = piv.defaults;
    if (!p.defaultBodyWeights) {
      PU = this.scratch('pu', 2 * K * np);
      weightPivots(piv, K, p.tables, PU);
    }
    const rmax = p.ratio;
    const rmin = p.ratioMin;

    // Pivots in order of their distance to each hand-over window: the nearest bound best.
    const order = this.order(nq * np);
    for (let qi = 0; qi < nq; qi++) {
      for (let j = 0; j < np; j++) order[qi * np + j] = j;
      const sub = order.subarray(qi * np, (qi + 1) * np);
      sub.sort((a, b) => QP[qi * np + a]! - QP[qi * np + b]!);
    }

    // Seeds: the pairs with the lowest bounds among every SEED_STRIDE-th cluster, evaluated in
    // full, so that the cut-off is low from the start.
    const seeds = this.seeds;
    seeds.reset(SEED_COUNT);
    for (let u = 0; u < K; u += SEED_STRIDE) {
      const r0 = RW[u]! * rscale + BOUND_SLACK;
      const r1 = RW[K + u]! * rscale + BOUND_SLACK;
      for (let qi = 0; qi < nq; qi++) {
        const s = qSup[qi]!;
        const lb = pivotBound(QP, qi * np, PU, (s * K + u) * np, np, order, rmax, rmin, Infinity) - (s === 0 ? r0 : r1);
        seeds.offer(lb, u * nq + qi);
      }
    }
    for (let k = 0; k < seeds.n; k++) {
      const pair = seeds.item[k]!;
      const u = (pair / nq) | 0;
      const qi = pair - u * nq;
      const rep = db.clusterStart[u]!;
      localizeWindow(db.frames, rep, L, db.align, rep * ALIGN_STRIDE, this.repWin, 0);
      const to = (2 * qSup[qi]! + db.support[rep]!) * 32;
      const cut = this.cutoff();
      const d = windowCost(qWin, qi * W, this.repWin, 0, L, win, T, to, cut);
      this.evaluations++;
      if (d <= cut) this.offer(d, rep, qi);
    }

    // Intervals of D(Q, P) over blocks of hand-over starts (block nb is all of them), per query
    // foot: a cluster whose pivot distances lie far outside a block's intervals is skipped for
    // the whole block at once.
    const nb = Math.ceil(nq / BLOCK);
    const IV = this.scratch('iv', (nb + 1) * 2 * 2 * np);
    IV.fill(Infinity);
    for (let g = 0; g <= nb; g++) {
      for (let sft = 0; sft < 2; sft++) {
        const o = ((g * 2 + sft) * 2) * np;
        for (let j = 0; j < np; j++) IV[o + np + j] = -Infinity;
      }
    }
    for (let qi = 0; qi < nq; qi++) {
      const sft = qSup[qi]!;
      for (let pass = 0; pass < 2; pass++) {
        const g = pass === 0 ? (qi / BLOCK) | 0 : nb;
        const o = ((g * 2 + sft) * 2) * np;
        for (let j = 0; j < np; j++) {
          const a = QP[qi * np + j]!;
          if (a < IV[o + j]!) IV[o + j] = a;
          if (a > IV[o + np + j]!) IV[o + np + j] = a;
        }
      }
    }

    // Every cluster: the block bounds, then each start's pivot bound (stopping once it passes the
    // cut-off), then D to the kept window minus the radius, then, if that bound holds too, every
    // window of the interval.
    const mark = this.mark;
    const FF = db.firstFrames;
    const w0 = win[0]!;
    let expanded = 0;
    for (let u = 0; u < K; u++) {
      const r0 = RW[u]! * rscale + BOUND_SLACK;
      const r1 = RW[K + u]! * rscale + BOUND_SLACK;
      let cut = this.cutoff();
      if (blockBound(IV, nb, np, PU, K, u, r0, r1, rmax, rmin, cut) > cut) continue;
      const rep = db.clusterStart[u]!;
      const end = db.clusterEnd[u]!;
      const repSup = db.support[rep]!;
      let localized = false;
      let any = false;
      for (let qi = 0; qi < nq; qi++) {
        mark[qi] = 0;
        cut = this.cutoff();
        if (qi % BLOCK === 0 && blockBound(IV, (qi / BLOCK) | 0, np, PU, K, u, r0, r1, rmax, rmin, cut) > cut) {
          const stop = Math.min(nq, qi + BLOCK);
          for (let k = qi + 1; k < stop; k++) mark[k] = 0;
          qi = stop - 1;
          continue;
        }
        const s = qSup[qi]!;
        const r = s === 0 ? r0 : r1;
        const lb = pivotBound(QP, qi * np, PU, (s * K + u) * np, np, order, rmax, rmin, cut + r) - r;
        this.bounds++;
        if (lb > cut) continue;
        // D to the kept window: its first frame is precomputed; the rest is localised only if needed.
        this.evaluations++;
        this.keptEvaluations++;
        let d = firstFrameCost(qWin, qi * W, FF, rep * 112, w0, T, 3 * s * 32, cut + r);
        if (d > cut + r) continue;
        if (!localized) {
          localizeWindow(db.frames, rep, L, db.align, rep * ALIGN_STRIDE, this.repWin, 0);
          localized = true;
        }
        d = restCost(qWin, qi * W, this.repWin, 0, L, win, T, 3 * s * 32, d, cut + r);
        if (d - r > cut) continue;
        if (s === repSup) {
          // The bound's weights are the kept window's own: d is its exact cost.
          if (d <= cut) this.offer(d, rep, qi);
          if (end - rep === 1) continue;
        }
        mark[qi] = 1;
        any = true;
      }
      if (!any) continue;
      expanded++;
      for (let f = rep; f < end; f++) {
        let memLocalized = false;
        const fs = db.support[f]!;
        for (let qi = 0; qi < nq; qi++) {
          if (mark[qi] === 0) continue;
          const s = qSup[qi]!;
          if (f === rep && s === repSup) continue;
          const cut = this.cutoff();
          const to = (2 * s + fs) * 32;
          this.evaluations++;
          this.memberEvaluations++;
          let d = firstFrameCost(qWin, qi * W, FF, f * 112, w0, T, to, cut);
          if (d > cut) continue;
          if (!memLocalized) {
            localizeWindow(db.frames, f, L, db.align, f * ALIGN_STRIDE, this.memWin, 0);
            memLocalized = true;
          }
          d = restCost(qWin, qi * W, this.memWin, 0, L, win, T, to, d, cut);
          if (d <= cut) this.offer(d, f, qi);
        }
      }
    }
    return this.result(p, expanded);
  }

  private order(n: number): Int32Array {
    if (this.orderBuf.length < n) this.orderBuf = new Int32Array(n);
    return this.orderBuf;
  }

  private scratch(name: 'qp' | 'pu' | 'iv' | 'rw', n: number): Float64Array {
    let a = this.buffers[name];
    if (a === undefined || a.length < n) {
      a = new Float64Array(n);
      this.buffers[name] = a;
    }
    return a;
  }

  /** The slow obvious search: D in full for every window and every hand-over start. */
  bruteForce(query: SearchQuery, options: Partial<SearchOptions> = {}): SearchResult {
    const o = { ...DEFAULT_SEARCH_OPTIONS, ...options };
    const p = this.prepare(query, o);
    const db = this.db;
    const L = db.windowFrames;
    const W = L * BODY_FRAME_STRIDE;
    for (let c = 0; c < db.clipNames.length; c++) {
      for (let f = db.clipStart[c]!; f <= db.clipStart[c + 1]! - L; f++) {
        localizeWindow(db.frames, f, L, db.align, f * ALIGN_STRIDE, this.memWin, 0);
        const fs = db.support[f]!;
        for (let qi = 0; qi < p.nq; qi++) {
          const to = (2 * p.qSupport[qi]! + fs) * 2 * BODY_COUNT;
          const d = windowCost(this.qWin, qi * W, this.memWin, 0, L, p.tables.window, p.tables.body, to, Infinity);
          this.evaluations++;
          this.offer(d, f, qi);
        }
      }
    }
    return this.result(p, 0);
  }

  private prepare(query: SearchQuery, o: SearchOptions): Prepared {
    const db = this.db;
    const range = handoverRange(db, query.contactEndTime ?? 0, o);
    const traj = prepareTrajectory(db, query, range);
    const tables = buildWeightTables(o.weights, db.window);
    const L = db.windowFrames;
    const W = L * BODY_FRAME_STRIDE;
    const nq = range.last - range.first + 1;
    if (this.qWin.length < nq * W) {
      this.qWin = new Float64Array(nq * W);
      this.qAlign = new Float64Array(nq * ALIGN_STRIDE);
      this.qSupport = new Uint8Array(nq);
    }
    for (let qi = 0; qi < nq; qi++) {
      const f = range.first + qi;
      alignmentOf(traj, f * BODY_FRAME_STRIDE, this.qAlign, qi * ALIGN_STRIDE);
      localizeWindow(traj, f, L, this.qAlign, qi * ALIGN_STRIDE, this.qWin, qi * W);
      supportOfFrames(traj.subarray(f * BODY_FRAME_STRIDE, (f + 1) * BODY_FRAME_STRIDE), 1, db.bodyMass, db.bodyCom, this.qSupport, qi);
    }
    let ratio = 0;
    let ratioMin = Infinity;
    for (let i = 0; i < L; i++) {
      ratio = Math.max(ratio, tables.window[i]! / db.window[i]!);
      ratioMin = Math.min(ratioMin, tables.window[i]! / db.window[i]!);
    }
    if (this.mark.length < nq) this.mark = new Uint8Array(nq);
    const w = o.weights;
    const defaultBodyWeights =
      w.position === undefined && w.orientation === undefined && w.supportPosition === undefined && w.supportOrientation === undefined;
    const cap = o.alternatives + 1;
    if (this.topCost.length < cap) {
      this.topCost = new Float64Array(cap);
      this.topFrame = new Int32Array(cap);
      this.topQ = new Int32Array(cap);
    }
    this.topCap = cap;
    this.topN = 0;
    this.separationFrames = o.separation * db.rate;
    this.band = o.alternativeBand;
    this.evaluations = 0;
    this.keptEvaluations = 0;
    this.memberEvaluations = 0;
    this.bounds = 0;
    return { nq, first: range.first, tables, qSupport: this.qSupport, ratio, ratioMin, defaultBodyWeights };
  }

  /** The cost above which a candidate cannot enter the best few. */
  private cutoff(): number {
    let c = this.topN < this.topCap ? Infinity : this.topCost[this.topN - 1]!;
    if (this.topN > 0) {
      const b = this.topCost[0]! * this.band;
      if (b < c) c = b;
    }
    return c;
  }

  /** True when (cost, frame, q) ranks before entry j: lower cost, then earlier frame, then earlier start. */
  private before(cost: number, frame: number, q: number, j: number): boolean {
    const c = this.topCost[j]!;
    if (cost !== c) return cost < c;
    const f = this.topFrame[j]!;
    if (frame !== f) return frame < f;
    return q < this.topQ[j]!;
  }

  /**
   * Offers a candidate to the best few. Entries in the same clip closer than the separation are
   * one answer: the better one stays.
   */
  private offer(cost: number, frame: number, q: number): void {
    const db = this.db;
    const clip = db.clipOf[frame]!;
    let n = this.topN;
    for (let j = 0; j < n; j++) {
      const fj = this.topFrame[j]!;
      if (db.clipOf[fj] === clip && Math.abs(fj - frame) < this.separationFrames && !this.before(cost, frame, q, j)) {
        return;
      }
    }
    // Drop the entries this one supersedes.
    let k = 0;
    for (let j = 0; j < n; j++) {
      const fj = this.topFrame[j]!;
      if (db.clipOf[fj] === clip && Math.abs(fj - frame) < this.separationFrames) continue;
      this.topCost[k] = this.topCost[j]!;
      this.topFrame[k] = fj;
      this.topQ[k] = this.topQ[j]!;
      k++;
    }
    n = k;
    if (n === this.topCap) {
      if (!this.before(cost, frame, q, n - 1)) {
        this.topN = n;
        return;
      }
      n--;
    }
    let i = n;
    while (i > 0 && this.before(cost, frame, q, i - 1)) {
      this.topCost[i] = this.topCost[i - 1]!;
      this.topFrame[i] = this.topFrame[i - 1]!;
      this.topQ[i] = this.topQ[i - 1]!;
      i--;
    }
    this.topCost[i] = cost;
    this.topFrame[i] = frame;
    this.topQ[i] = q;
    this.topN = n + 1;
  }

  private result(p: Prepared, expanded: number): SearchResult {
    const matches: SearchMatch[] = [];
    const limit = this.topCost[0]! * this.band;
    for (let j = 0; j < this.topN; j++) {
      if (j > 0 && this.topCost[j]! > limit) break;
      matches.push(this.match(p, this.topFrame[j]!, this.topQ[j]!));
    }
    const stats: SearchStats = {
      handoverStarts: p.nq,
      pairs: this.db.windowCount * p.nq,
      evaluations: this.evaluations,
      keptEvaluations: this.keptEvaluations,
      memberEvaluations: this.memberEvaluations,
      pivotBounds: this.bounds,
      clustersExpanded: expanded,
      clusters: this.db.clusterCount,
    };
    return { best: matches[0]!, alternatives: matches.slice(1), stats };
  }

  private match(p: Prepared, frame: number, qi: number): SearchMatch {
    const db = this.db;
    const L = db.windowFrames;
    const W = L * BODY_FRAME_STRIDE;
    const clip = db.clipOf[frame]!;
    localizeWindow(db.frames, frame, L, db.align, frame * ALIGN_STRIDE, this.memWin, 0);
    windowBodyDistances(this.qWin, qi * W, this.memWin, 0, L, p.tables.window, this.dist, 0);
    const qs = p.qSupport[qi]!;
    const cs = db.support[frame]!;
    const k = 2 * qs + cs;
    const breakdown = {} as CostBreakdown;
    for (const g of BODY_GROUPS) breakdown[g] = { position: 0, orientation: 0 };
    let distance = 0;
    for (let b = 0; b < BODY_COUNT; b++) {
      const g = BODY_GROUPS[p.tables.group[k * BODY_COUNT + b]!]!;
      const cp = p.tables.body[k * 2 * BODY_COUNT + b]! * this.dist[b]!;
      const co = p.tables.body[k * 2 * BODY_COUNT + BODY_COUNT + b]! * this.dist[BODY_COUNT + b]!;
      breakdown[g].position += cp;
      breakdown[g].orientation += co;
      distance += cp + co;
    }
    // Alignment: clip frame -> simulation, from the two first frames' roots.
    const qa = this.qAlign;
    const qo = qi * ALIGN_STRIDE;
    const ca = frame * ALIGN_STRIDE;
    let yaw = Math.atan2(qa[qo + 1]!, qa[qo]!) - Math.atan2(db.align[ca + 1]!, db.align[ca]!);
    if (yaw > Math.PI) yaw -= 2 * Math.PI;
    else if (yaw <= -Math.PI) yaw += 2 * Math.PI;
    const cy = Math.cos(yaw);
    const sy = Math.sin(yaw);
    const rx = db.align[ca + 4]!;
    const rz = db.align[ca + 5]!;
    return {
      clip,
      clipName: db.clipNames[clip]!,
      clipTime: (frame - db.clipStart[clip]!) / db.rate,
      handoverTime: (p.first + qi) / db.rate,
      alignment: { yaw, x: qa[qo + 4]! - (cy * rx + sy * rz), z: qa[qo + 5]! - (-sy * rx + cy * rz) },
      distance,
      breakdown,
      support: { query: SUPPORT_BODIES[qs]!, clip: SUPPORT_BODIES[cs]! },
    };
  }
}

/** Sums a breakdown (for checks and display). */
export function breakdownTotal(b: CostBreakdown): number {
  let s = 0;
  for (const g of BODY_GROUPS) s += b[g].position + b[g].orientation;
  return s;
}
