/**
 * The motion search (paper section 3): finds the library window, and the hand-over time after the
 * impact, that best matches a simulated trajectory under the window distance D (window.ts).
 *
 * The fast path is EXACT: it returns the same best match as the brute force over every window
 * (every library frame with a whole window left, every hand-over start); no heuristic can lose it.
 * It walks the unique-frame clusters (database.ts: intervals of window starts around a kept
 * frame, with per-body radii) and prunes with lower bounds only:
 *   1. Pivot bounds (pivots.ts, bounds.ts): D(Q, P) to a few (6) fixed library windows P is computed
 *      once per hand-over start; |D(Q, P) - D(P, U)| - radius(U) bounds D from Q to every window
 *      of cluster U (triangle inequality: positions and geodesic angles are metrics, and raising
 *      the candidate's support foot only adds cost). Checked first for a whole block of hand-over
 *      starts at once (intervals of D(Q, P)), then per start, stopping once past the cut-off.
 *   2. The per-component pivot bound (bounds.ts componentBound): each of D's 32 components (per
 *      body, position and orientation) is a metric, so the triangle inequality holds per
 *      component and the bounds add up; about 0.8 of D on the queries the response pipeline
 *      sends (simulated, far from every clip), where the bound on the sum is weak. Checked first
 *      for each block of hand-over starts at once (intervals), then per start.
 *   3. D to the cluster's kept window minus its radius, body by body, largest expected
 *      contribution first (term-order.ts, window.ts bodyMajorCost), stopped as soon as the exact
 *      part plus the component bounds of the bodies left passes the cut-off; a candidate that gets
 *      through is ranked by the canonical sum (the brute force's, bit for bit).
 *      Groups of 16 clusters are also skipped at once when the pivot intervals allow.
 *   4. Only clusters that survive all of these have their windows evaluated, each again with early exit.
 * The cut-off is the worst of the best few kept (best-few.ts), at most alternativeBand times the
 * best; a seeding pass evaluates the most promising pairs (by the component block bound) first
 * so that it is low early.
 * Allocation: the result objects and a few per-query scratch buffers (reused), nothing per window.
 */
import { BODY_COUNT, BODY_FRAME_STRIDE, SUPPORT_BODIES } from '../character/layout.ts';
import type { SearchDatabase } from './database.ts';
import { supportOfFrames } from './database.ts';
import { DEFAULT_SEARCH_OPTIONS, handoverRange, prepareTrajectory } from './query.ts';
import type { SearchOptions, SearchQuery } from './query.ts';
import { BODY_GROUPS, buildWeightTables } from './weights.ts';
import type { BodyGroup, WeightTables } from './weights.ts';
import { BLOCK, GROUP, boundSlack, componentBlockBound, componentBound, fillComponentOrder, LowestFew, COMPONENT_SEED_CLUSTERS, COMPONENT_SEED_COUNT, COMPONENT_SEED_STRIDE, blockBound, buildGroupTables, groupBound, pivotBound } from './bounds.ts';
import { BestFew } from './best-few.ts';
import { weightPivots, weightRadii } from './pivots.ts';
import { componentScale, fillBodyOrder } from './term-order.ts';
import { ALIGN_STRIDE, alignmentOf, firstFrameCost, localizeWindow, bodyMajorCost, restCostLocalizing, windowBodyDistances, windowCost } from './window.ts';
import { B2 } from './pivots.ts';
import type { LocalizedFrames } from './window.ts';
import { datan2, dcos, dsin } from '../motion/dmath.ts';
import { less, localReach, reachBoxBound, reachTerm, reachTermBound, targetBoxes, type LocalReach } from './reach.ts';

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
  /** The reach target per hand-over start (reach.ts; weight 0 without one). */
  reach: LocalReach;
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
  private reachBoxes: Float64Array = new Float64Array(0);
  private qReach: LocalReach = { target: new Float64Array(0), weight: 0, tolerance: 0, scale: 1 };
  private readonly repWin: Float64Array;
  private readonly memWin: Float64Array;
  private readonly dist = new Float64Array(2 * BODY_COUNT);
  private readonly top = new BestFew();
  private defaultGroups: Float64Array | null = null;
  private readonly repHave: LocalizedFrames = { have: 0 };
  private readonly memHave: LocalizedFrames = { have: 0 };
  private evaluations = 0;
  private keptEvaluations = 0;
  private memberEvaluations = 0;
  private bounds = 0;
  private buffers: Partial<Record<'qp' | 'qr' | 'qu' | 'ci' | 'pu' | 'iv' | 'rw' | 'gt', Float64Array>> = {};
  /** Component orders and weights of the two lower-bound tables (componentBound). */
  private readonly comp = [new Int32Array(32), new Int32Array(32)];
  private readonly compW = [new Float64Array(32), new Float64Array(32)];
  private readonly compScale = new Float64Array(32);
  private readonly compKey = new Float64Array(32);
  private readonly mc = new Float64Array(32);
  private readonly bnd = new Float64Array(BODY_COUNT);
  private readonly bodyOrder = [new Int32Array(BODY_COUNT), new Int32Array(BODY_COUNT)];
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
    const rscale = p.ratio * (1 + 1e-9);
    const slack = boundSlack(T, p.ratio);

    // Unit component distances (database window weights) from every hand-over window to every
    // pivot, for the per-component bound; and D to every pivot with the query foot's lower-bound
    // table (QP), their weighted sum when the window weights are the database's.
    const QU = this.scratch('qu', nq * np * B2);
    const QP = this.scratch('qp', nq * np);
    const dist = this.dist;
    for (let qi = 0; qi < nq; qi++) {
      const to = 3 * qSup[qi]! * B2;
      for (let j = 0; j < np; j++) {
        windowBodyDistances(qWin, qi * W, piv.windows, j * W, L, db.window, dist, 0);
        let d = 0;
        for (let c = 0; c < B2; c++) {
          QU[(qi * B2 + c) * np + j] = dist[c]!;
          d += T[to + c]! * dist[c]!;
        }
        QP[qi * np + j] = win === db.window ? d : windowCost(qWin, qi * W, piv.windows, j * W, L, win, T, to, Infinity);
      }
    }
    // Their intervals over each block of starts, per query foot (componentBlockBound).
    const nbk = Math.ceil(nq / BLOCK);
    const CI = this.scratch('ci', nbk * 2 * 2 * B2 * np);
    for (let g = 0; g < nbk; g++) {
      for (let sft = 0; sft < 2; sft++) {
        const o = (g * 2 + sft) * 2 * B2 * np;
        CI.fill(Infinity, o, o + B2 * np);
        CI.fill(-Infinity, o + B2 * np, o + 2 * B2 * np);
      }
    }
    for (let qi = 0; qi < nq; qi++) {
      const o = (((qi / BLOCK) | 0) * 2 + qSup[qi]!) * 2 * B2 * np;
      for (let k = 0; k < B2 * np; k++) {
        const a = QU[qi * B2 * np + k]!;
        if (a < CI[o + k]!) CI[o + k] = a;
        if (a > CI[o + B2 * np + k]!) CI[o + B2 * np + k] = a;
      }
    }
    const comp = this.comp;
    const compW = this.compW;
    const mc = this.mc;
    const bnd = this.bnd;
    const bodyOrder = this.bodyOrder;
    const cscale = this.compScale;
    componentScale(db.termScale, db.window, cscale);
    fillComponentOrder(T, 0, cscale, comp[0]!, compW[0]!, this.compKey);
    fillComponentOrder(T, 3 * B2, cscale, comp[1]!, compW[1]!, this.compKey);
    fillBodyOrder(T, 0, cscale, bodyOrder[0]!, this.compKey);
    fillBodyOrder(T, 3 * B2, cscale, bodyOrder[1]!, this.compKey);
    const unit = piv.unit;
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
      const o = qi * np;
      // Insertion sort of a handful of pivots: no allocation, stable.
      for (let j = 0; j < np; j++) {
        let k = j;
        while (k > 0 && QP[o + order[o + k - 1]!]! > QP[o + j]!) {
          order[o + k] = order[o + k - 1]!;
          k--;
        }
        order[o + k] = j;
      }
    }

    // Seeds: every start of the (cluster, block of starts) pairs with the lowest per-component
    // block bounds (among every COMPONENT_SEED_STRIDE-th cluster), evaluated in full, so that the
    // cut-off is low from the start (on the pipeline's queries, a third fewer evaluations than
    // seeding by the bound on the sum).
    const seeds = this.seeds;
    this.seedByComponents(CI, nbk, unit, RW, K, np, rscale, slack, rmin);
    for (let k = 0; k < seeds.n; k++) {
      const item = seeds.item[k]!;
      const u = (item / nbk) | 0;
      const g = item - u * nbk;
      const rep = db.clusterStart[u]!;
      localizeWindow(db.frames, rep, L, db.align, rep * ALIGN_STRIDE, this.repWin, 0);
      const stop = Math.min(nq, (g + 1) * BLOCK);
      for (let qi = g * BLOCK; qi < stop; qi++) {
        const to = (2 * qSup[qi]! + db.support[rep]!) * 32;
        const cut = this.top.cutoff();
        const m = this.reachCost(p, rep, qi);
        if (m > cut) continue;
        const d = windowCost(qWin, qi * W, this.repWin, 0, L, win, T, to, less(cut, m));
        this.evaluations++;
        if (d + m <= cut) this.top.offer(d + m, rep, qi);
      }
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
    const repHave = this.repHave;
    const memHave = this.memHave;
    const w0 = win[0]!;
    let expanded = 0;
    const GT = this.groupTables(PU, RW, K, np);
    const TB = p.reach.weight > 0 ? (this.reachBoxes = targetBoxes(p.reach, nq, BLOCK, this.reachBoxes)) : this.reachBoxes;
    for (let u = 0; u < K; u++) {
      if (u % GROUP === 0) {
        const gcut = this.top.cutoff();
        if (groupBound(IV, nb, np, GT, (u / GROUP) | 0, rmax, rmin, rscale, slack, gcut) > gcut) {
          u += GROUP - 1;
          continue;
        }
      }
      const r0 = RW[u]! * rscale + slack;
      const r1 = RW[K + u]! * rscale + slack;
      let cut = this.top.cutoff();
      // D's bounds for the cluster against a block of starts, with the reach term's least over
      // that block taken off the cut-off (targetBoxes, reachBoxBound).
      const reachOn = p.reach.weight > 0;
      let bc = reachOn ? cut - reachBoxBound(p.reach, TB, nb, db.clusterReach, u) : cut;
      if (blockBound(IV, nb, np, PU, K, u, r0, r1, rmax, rmin, bc) > bc) continue;
      const rep = db.clusterStart[u]!;
      const end = db.clusterEnd[u]!;
      const repSup = db.support[rep]!;
      repHave.have = 0;
      let any = false;
      for (let qi = 0; qi < nq; qi++) {
        mark[qi] = 0;
        cut = this.top.cutoff();
        if (qi % BLOCK === 0) bc = reachOn ? cut - reachBoxBound(p.reach, TB, (qi / BLOCK) | 0, db.clusterReach, u) : cut;
        if (qi % BLOCK === 0 && (blockBound(IV, (qi / BLOCK) | 0, np, PU, K, u, r0, r1, rmax, rmin, bc) > bc || (this.blockComponents(CI, (qi / BLOCK) | 0, unit, u, np, r0, r1, rmin, bc) > bc))) {
          const stop = Math.min(nq, qi + BLOCK);
          for (let k = qi + 1; k < stop; k++) mark[k] = 0;
          qi = stop - 1;
          continue;
        }
        const s = qSup[qi]!;
        // The reach term's least value over the cluster: D's bounds plus it bound D + R.
        const rb = this.reachBound(p, u, qi);
        if (rb > cut) continue;
        const r = (s === 0 ? r0 : r1) - rb;
        const lb = pivotBound(QP, qi * np, PU, (s * K + u) * np, np, order, rmax, rmin, cut + r) - r;
        this.bounds++;
        if (lb > cut) continue;
        if (rmin * componentBound(QU, qi * B2 * np, unit, u * B2 * np, np, comp[s]!, compW[s]!, (cut + r) / rmin, mc) - r > cut) continue;
        this.evaluations++;
        this.keptEvaluations++;
        // D to the kept window, its terms largest expected contribution first, the window
        // localised only as far as they go.
        // D to the kept window body by body, the component bounds standing in for the bodies not
        // summed yet, so a pair near the cut-off stops once the exact part tips the balance.
        const to = 3 * s * B2;
        const f = rmin * (1 - 1e-9);
        let rest = 0;
        for (let b = 0; b < BODY_COUNT; b++) {
          const v = f * (T[to + b]! * mc[b]! + T[to + BODY_COUNT + b]! * mc[BODY_COUNT + b]!);
          bnd[b] = v;
          rest += v;
        }
        localizeRest(db.frames, rep, db.align, rep * ALIGN_STRIDE, this.repWin, repHave, L);
        const d = bodyMajorCost(qWin, qi * W, this.repWin, L, win, T, to, bodyOrder[s]!, bnd, rest, cut + r);
        if (d - r > cut) continue;
        if (s === repSup) {
          // The bound's weights are the kept window's own, so d is its cost, up to the rounding
          // of the term order: rank it by the canonical sum (the brute force's, bit for bit).
          const m = this.reachCost(p, rep, qi);
          if (d + m <= cut * (1 + 1e-9) + 1e-12) {
            localizeRest(db.frames, rep, db.align, rep * ALIGN_STRIDE, this.repWin, repHave, L);
            const exact = windowCost(qWin, qi * W, this.repWin, 0, L, win, T, 3 * s * 32, less(cut, m));
            if (exact + m <= cut) this.top.offer(exact + m, rep, qi);
          }
          if (end - rep === 1) continue;
        }
        mark[qi] = 1;
        any = true;
      }
      if (!any) continue;
      expanded++;
      for (let f = rep; f < end; f++) {
        memHave.have = 1;
        const fs = db.support[f]!;
        for (let qi = 0; qi < nq; qi++) {
          if (mark[qi] === 0) continue;
          const s = qSup[qi]!;
          if (f === rep && s === repSup) continue;
          const cut = this.top.cutoff();
          const m = this.reachCost(p, f, qi);
          if (m > cut) continue;
          const dcut = less(cut, m);
          const to = (2 * s + fs) * 32;
          this.evaluations++;
          this.memberEvaluations++;
          let d = firstFrameCost(qWin, qi * W, FF, f * 112, w0, T, to, dcut);
          if (d > dcut) continue;
          d = restCostLocalizing(qWin, qi * W, db.frames, f, db.align, f * ALIGN_STRIDE, this.memWin, memHave, L, win, T, to, d, dcut);
          if (d + m <= cut) this.top.offer(d + m, f, qi);
        }
      }
    }
    return this.result(p, expanded);
  }

  /**
   * Per group of GROUP consecutive clusters and query foot: the range of each pivot's D(P, U) and
   * the largest weighted radius (groupBound's tables). Cached for the default body weights.
   */
  private groupTables(PU: Float64Array, RW: Float64Array, K: number, np: number): Float64Array {
    const isDefault = PU === this.db.pivots.defaults && RW === this.db.clusterRadiusDefault;
    if (isDefault && this.defaultGroups !== null) return this.defaultGroups;
    const ng = Math.ceil(K / GROUP);
    const stride = 2 * (2 * np + 1);
    const G = isDefault ? new Float64Array(ng * stride) : this.scratch('gt', ng * stride);
    buildGroupTables(PU, RW, K, np, G);
    if (isDefault) this.defaultGroups = G;
    return G;
  }

  /**
   * The smaller over the query feet present in block g of the per-component block bound, minus
   * the cluster's radius (r0, r1 per foot). May return early once it is known to be <= cut.
   */
  private blockComponents(CI: Float64Array, g: number, unit: Float64Array, u: number, np: number, r0: number, r1: number, rmin: number, cut: number): number {
    let best = Infinity;
    for (let s = 0; s < 2; s++) {
      const o = (g * 2 + s) * 2 * B2 * np;
      if (CI[o]! === Infinity) continue;
      const r = s === 0 ? r0 : r1;
      const lb = rmin * componentBlockBound(CI, o, unit, u * B2 * np, np, this.comp[s]!, this.compW[s]!, (cut + r) / rmin) - r;
      if (lb < best) best = lb;
      if (best <= cut) return best;
    }
    return best;
  }

  /**
   * Seeds: the (cluster, block of starts) pairs with the lowest per-component block bounds among
   * every COMPONENT_SEED_STRIDE-th cluster (or fewer: about COMPONENT_SEED_CLUSTERS in all), into
   * this.seeds (item u * nbk + g).
   */
  private seedByComponents(CI: Float64Array, nbk: number, unit: Float64Array, RW: Float64Array, K: number, np: number, rscale: number, slack: number, rmin: number): void {
    const seeds = this.seeds;
    seeds.reset(COMPONENT_SEED_COUNT);
    // A budget of clusters, not a fixed stride: on the paper-size library a fixed stride of 8 cost
    // more than half of a query near the library (measured side by side), and found no better seeds.
    const stride = Math.max(COMPONENT_SEED_STRIDE, Math.ceil(K / COMPONENT_SEED_CLUSTERS));
    for (let u = 0; u < K; u += stride) {
      const r0 = RW[u]! * rscale + slack;
      const r1 = RW[K + u]! * rscale + slack;
      for (let g = 0; g < nbk; g++) {
        const bar = seeds.bar();
        const lb = this.blockComponents(CI, g, unit, u, np, r0, r1, rmin, bar);
        if (lb < bar) seeds.offer(lb, u * nbk + g);
      }
    }
  }

  /** The reach term of library window f against hand-over start qi. */
  private reachCost(p: Prepared, f: number, qi: number): number {
    return p.reach.weight === 0 ? 0 : reachTerm(p.reach, this.db.reach, f, qi);
  }

  /** A lower bound on the reach term over cluster u's windows against hand-over start qi. */
  private reachBound(p: Prepared, u: number, qi: number): number {
    return p.reach.weight === 0 ? 0 : reachTermBound(p.reach, this.db.clusterReach, u, qi);
  }

  private order(n: number): Int32Array {
    if (this.orderBuf.length < n) this.orderBuf = new Int32Array(n);
    return this.orderBuf;
  }

  private scratch(name: 'qp' | 'qr' | 'qu' | 'ci' | 'pu' | 'iv' | 'rw' | 'gt', n: number): Float64Array {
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
          this.top.offer(d + this.reachCost(p, f, qi), f, qi);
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
      supportOfFrames(traj, f, 1, db.bodyMass, db.bodyCom, this.qSupport, qi);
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
    this.top.reset(o.alternatives + 1, o.separation * db.rate, o.alternativeBand, db.clipOf);
    this.qReach = localReach(query.reach, this.qAlign, ALIGN_STRIDE, nq, this.qReach);
    this.evaluations = 0;
    this.keptEvaluations = 0;
    this.memberEvaluations = 0;
    this.bounds = 0;
    return { nq, first: range.first, tables, qSupport: this.qSupport, ratio, ratioMin, defaultBodyWeights, reach: this.qReach };
  }

  private result(p: Prepared, expanded: number): SearchResult {
    const matches: SearchMatch[] = [];
    const n = this.top.reported();
    for (let j = 0; j < n; j++) matches.push(this.match(p, this.top.frame[j]!, this.top.start[j]!));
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
    const reach = this.reachCost(p, frame, qi);
    distance += reach;
    // Alignment: clip frame -> simulation, from the two first frames' roots.
    const qa = this.qAlign;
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
      handoverTime: (p.first + qi) / db.rate,
      alignment: { yaw, x: qa[qo + 4]! - (cy * rx + sy * rz), z: qa[qo + 5]! - (-sy * rx + cy * rz) },
      distance,
      breakdown,
      reach,
      support: { query: SUPPORT_BODIES[qs]!, clip: SUPPORT_BODIES[cs]! },
    };
  }
}

/** Localises frames state.have .. L-1 of the window starting at `start` into B (see orderedCost). */
function localizeRest(frames: Float32Array, start: number, align: Float64Array, alo: number, B: Float64Array, state: LocalizedFrames, L: number): void {
  while (state.have < L) {
    localizeWindow(frames, start + state.have, 1, align, alo, B, state.have * BODY_FRAME_STRIDE);
    state.have++;
  }
}

/** Sums a breakdown (for checks and display). */
export function breakdownTotal(b: CostBreakdown): number {
  let s = 0;
  for (const g of BODY_GROUPS) s += b[g].position + b[g].orientation;
  return s;
}
