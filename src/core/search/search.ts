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
import { ALIGN_STRIDE, alignmentOf, localizeWindow, windowBodyDistances, windowCost } from './window.ts';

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
  clustersExpanded: number;
  clusters: number;
}

export interface SearchResult {
  best: SearchMatch;
  /** The next best matches, best first: distinct clips, or clip times at least `separation` apart. */
  alternatives: SearchMatch[];
  stats: SearchStats;
}

interface Prepared {
  nq: number;
  first: number;
  tables: WeightTables;
  qSupport: Uint8Array;
  /** Max over window frames of query window weight / database window weight. */
  ratio: number;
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
  private evaluations = 0;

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
    const W = L * BODY_FRAME_STRIDE;
    const T = p.tables.body;
    const win = p.tables.window;
    const qWin = this.qWin;
    const qSup = p.qSupport;
    const rad = db.clusterRadius;
    // Per cluster and query foot: the weighted radius.
    const radW = new Float64Array(2);
    const mark = new Uint8Array(p.nq);
    let expanded = 0;
    for (let u = 0; u < db.clusterCount; u++) {
      const rep = db.clusterStart[u]!;
      const end = db.clusterEnd[u]!;
      localizeWindow(db.frames, rep, L, db.align, rep * ALIGN_STRIDE, this.repWin, 0);
      for (let s = 0; s < 2; s++) {
        const to = (3 * s) * 2 * BODY_COUNT;
        let r = 0;
        for (let b = 0; b < 2 * BODY_COUNT; b++) r += T[to + b]! * rad[u * 2 * BODY_COUNT + b]!;
        // A relative slack covers rounding in the bound.
        radW[s] = r * p.ratio * (1 + 1e-9) + 1e-12;
      }
      const repSup = db.support[rep]!;
      let any = false;
      for (let qi = 0; qi < p.nq; qi++) {
        const s = qSup[qi]!;
        const cut = this.cutoff();
        const to = (3 * s) * 2 * BODY_COUNT;
        const d = windowCost(qWin, qi * W, this.repWin, 0, L, win, T, to, cut + radW[s]!);
        this.evaluations++;
        mark[qi] = 0;
        if (d - radW[s]! > cut) continue;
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
        localizeWindow(db.frames, f, L, db.align, f * ALIGN_STRIDE, this.memWin, 0);
        const fs = db.support[f]!;
        for (let qi = 0; qi < p.nq; qi++) {
          if (mark[qi] === 0) continue;
          const s = qSup[qi]!;
          if (f === rep && s === repSup) continue;
          const cut = this.cutoff();
          const d = windowCost(qWin, qi * W, this.memWin, 0, L, win, T, (2 * s + fs) * 2 * BODY_COUNT, cut);
          this.evaluations++;
          if (d <= cut) this.offer(d, f, qi);
        }
      }
    }
    return this.result(p, expanded);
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
    for (let i = 0; i < L; i++) ratio = Math.max(ratio, tables.window[i]! / db.window[i]!);
    const cap = o.alternatives + 1;
    if (this.topCost.length < cap) {
      this.topCost = new Float64Array(cap);
      this.topFrame = new Int32Array(cap);
      this.topQ = new Int32Array(cap);
    }
    this.topCap = cap;
    this.topN = 0;
    this.separationFrames = o.separation * db.rate;
    this.evaluations = 0;
    return { nq, first: range.first, tables, qSupport: this.qSupport, ratio };
  }

  /** The cost above which a candidate cannot enter the best few. */
  private cutoff(): number {
    return this.topN < this.topCap ? Infinity : this.topCost[this.topN - 1]!;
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
    for (let j = 0; j < this.topN; j++) matches.push(this.match(p, this.topFrame[j]!, this.topQ[j]!));
    const stats: SearchStats = {
      handoverStarts: p.nq,
      pairs: this.db.windowCount * p.nq,
      evaluations: this.evaluations,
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
