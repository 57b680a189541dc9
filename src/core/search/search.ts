/**
 * The motion search (paper section 3): finds the library window, and the hand-over time after the
 * impact, that best matches a simulated trajectory under the window distance D (window.ts), plus
 * the reach term (reach.ts) when the query has a target.
 *
 * The fast path is EXACT: it returns the same best match, and the same alternatives, as the brute
 * force over every window (every library frame with a whole window left, every hand-over start);
 * no heuristic can lose them. It prunes with lower bounds only, from the feature index
 * (feature-index.ts: per body, window-weighted sums of positions and rotation matrices, whose
 * distances bound D; a tree of boxes over every library window):
 *   1. Best first over (tree node, set of hand-over starts) pairs, by a bound over the set: the
 *      distance from the box of the set's features to the node's box (feature-index.ts
 *      boxBound) bounds every window under it for each start, so a whole subtree is dropped,
 *      for a start, as soon as its bound passes the cut-off; the starts that remain go down
 *      together (the node's box and the windows' features are read once for all of them). With
 *      a reach target, the node's reach boxes (reach.ts reachBoxes) bound R for it too.
 *   2. At a leaf, each window's own features bound it per start, with the reach term added exactly.
 *   3. Only pairs that survive both are evaluated: D with early exit at the cut-off (first frame,
 *      then the rest localised as far as the sum goes), the brute force's sum bit for bit.
 * The cut-off is the worst of the best few kept (best-few.ts), at most alternativeBand times the
 * best, and it falls fast: the pairs with the least bounds are evaluated first. Once the least
 * bound left passes it, the search is done.
 * Allocation: the result objects and a few per-query scratch buffers (reused), nothing per window;
 * a searcher keeps LOCALIZED_SLOTS localised library windows across queries.
 */
import { BODY_FRAME_STRIDE } from '../character/layout.ts';
import { BestFew } from './best-few.ts';
import { boundSlack } from './bounds.ts';
import { BoundHeap } from './bound-heap.ts';
import type { SearchDatabase } from './database.ts';
import { supportOfFrames } from './database.ts';
import { FEATURE_STRIDE, boxBound, pointBound, windowFeatures } from './feature-index.ts';
import { describeMatch } from './match.ts';
import type { QueryWindows, SearchMatch } from './match.ts';
import { DEFAULT_SEARCH_OPTIONS, handoverRange, prepareTrajectory } from './query.ts';
import type { SearchOptions, SearchQuery } from './query.ts';
import { less, localReach, reachGroupBound, reachTerm, reachTermBound, type LocalReach } from './reach.ts';
import { buildStartTree, newStartTree, type StartTree } from './start-tree.ts';
import { buildWeightTables } from './weights.ts';
import { ALIGN_STRIDE, alignmentOf, firstFrameCost, localizeWindow, restCostLocalizing, windowCost } from './window.ts';

export { breakdownTotal } from './match.ts';
export type { CostBreakdown, SearchMatch } from './match.ts';

/**
 * A pair (library node, set of starts) splits the node when its extent times this is at least the
 * starts' spread, else the starts. 1.5: fewest bounds on the pipeline's queries (paper-size
 * library, mean of 24: 0.25 11,400, 0.5 9,500, 1 8,670, 1.5 8,580, 2 8,660, 4 9,030, 1000 9,840).
 */
const SPLIT_RATIO = 1.5;

/**
 * Localised library windows a searcher keeps (a power of two; 128: 1.1 MB). The pairs a query
 * evaluates fall on few windows, each met again for other hand-over starts: on the pipeline's
 * queries, 200 to 1,600 evaluations on 60 to 150 windows.
 */
const LOCALIZED_SLOTS = 128;

export interface SearchStats {
  handoverStarts: number;
  /** Windows times hand-over starts: the pairs the brute force evaluates in full. */
  pairs: number;
  /** Calls of the D kernel (each possibly stopped early). */
  evaluations: number;
  /** Feature bounds computed per hand-over start: against tree nodes' boxes, and against single windows. */
  nodeBounds: number;
  windowBounds: number;
  /** Tree leaves whose windows were bounded one by one (once per start). */
  leavesExpanded: number;
  /** Nodes of the feature tree. */
  nodes: number;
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

interface Prepared extends QueryWindows {
  nq: number;
  /** Max and min over window frames of query window weight / database window weight. */
  ratio: number;
  ratioMin: number;
  /** The reach target per hand-over start (reach.ts; weight 0 without one). */
  reach: LocalReach;
}

/**
 * A searcher over one database: holds the scratch buffers, so repeated queries allocate only the
 * result objects (and the bound heap, while it grows past its largest size so far). Not
 * re-entrant (one query at a time per searcher).
 */
export class MotionSearcher {
  readonly db: SearchDatabase;
  private qWin = new Float64Array(0);
  private qAlign = new Float64Array(0);
  private qSupport = new Uint8Array(0);
  private qFeatures = new Float64Array(0);
  private qReach: LocalReach = { target: new Float64Array(0), weight: 0, tolerance: 0, scale: 1 };
  private readonly memWin: Float64Array;
  private readonly dist = new Float64Array(32);
  private readonly top = new BestFew();
  private readonly heap = new BoundHeap();
  /**
   * Library windows localised for the leaves' evaluations, kept across pairs and queries (the
   * database does not change): slot f % LOCALIZED_SLOTS holds window f's frames as far as
   * restCostLocalizing went (frame 0 is read from firstFrames).
   */
  private readonly slotWin: Float64Array[] = [];
  private readonly slotHave: { have: number }[] = [];
  private readonly slotFrame = new Int32Array(LOCALIZED_SLOTS).fill(-1);
  private readonly starts: StartTree = newStartTree();
  private evaluations = 0;
  private nodeBounds = 0;
  private windowBounds = 0;
  private leaves = 0;

  constructor(db: SearchDatabase) {
    this.db = db;
    this.memWin = new Float64Array(db.windowFrames * BODY_FRAME_STRIDE);
    for (let k = 0; k < LOCALIZED_SLOTS; k++) {
      this.slotWin.push(new Float64Array(db.windowFrames * BODY_FRAME_STRIDE));
      this.slotHave.push({ have: 1 });
    }
  }

  /** The exact fast search (see the file comment). */
  search(query: SearchQuery, options: Partial<SearchOptions> = {}): SearchResult {
    const o = { ...DEFAULT_SEARCH_OPTIONS, ...options };
    const p = this.prepare(query, o);
    const db = this.db;
    const tree = db.features;
    const L = db.windowFrames;
    const W = L * BODY_FRAME_STRIDE;
    const nq = p.nq;
    if (this.qFeatures.length < nq * FEATURE_STRIDE) this.qFeatures = new Float64Array(nq * FEATURE_STRIDE);
    const QF = this.qFeatures;
    for (let qi = 0; qi < nq; qi++) windowFeatures(this.qWin, qi * W, L, db.window, QF, qi * FEATURE_STRIDE);
    const st = buildStartTree(this.starts, p.nq, p.support, p.tables.body, QF);
    // D with the query's window weights is at least ratioMin times D with the database's, which
    // the features bound; the slack covers the kernel's rounding (bounds.ts boundSlack).
    const rmin = p.ratioMin * (1 - 1e-9);
    const slack = boundSlack(p.tables.body, p.ratio);
    const reachOn = p.reach.weight > 0;
    const heap = this.heap;
    heap.clear();
    heap.push(-Infinity, 0, 0);
    while (heap.n > 0) {
      const key = heap.key[0]!;
      const node = heap.node[0]!;
      const qn = heap.starts[0]!;
      heap.pop();
      const cut = this.top.cutoff();
      if (key > cut) break;
      const c = tree.child[node]!;
      const qc = st.child[qn]!;
      if (c < 0 && qc < 0) {
        this.leaf(p, node, st.rep[qn]!, rmin, slack);
        continue;
      }
      // Split the library node, or the set of starts, whichever loosens the bound more.
      const splitNode = c >= 0 && (qc < 0 || tree.extent[node]! * SPLIT_RATIO >= st.spread[qn]!);
      for (let k = 0; k < 2; k++) {
        const n = splitNode ? c + k : node;
        const q = splitNode ? qn : qc + k;
        const qi = st.rep[q]!;
        const single = st.child[q]! < 0;
        // The reach term's bound: the start's own, or the least over a group's starts.
        let rb = 0;
        if (reachOn) {
          if (single) rb = reachTermBound(p.reach, tree.reach, n, qi);
          else rb = reachGroupBound(p.reach, tree.reach, n, st.begin[q]!, st.end[q]!);
        }
        if (rb > cut) continue;
        // A group is bounded by its box of features; a single start by its own, less a hair.
        const spread = single ? st.spread[q]! : 0;
        const stop = (cut - rb + slack) / rmin + spread;
        let lb = rmin * (boxBound(st.mid, q * FEATURE_STRIDE, st.half, q * FEATURE_STRIDE, tree, n, st.table, st.table0[q]!, stop) - spread) - slack + rb;
        this.nodeBounds++;
        if (lb < key) lb = key;
        if (lb <= cut) heap.push(lb, n, q);
      }
    }
    return this.result(p);
  }

  /** Bounds, and where the bound holds evaluates, every window of leaf `node` against start qi. */
  private leaf(p: Prepared, node: number, qi: number, rmin: number, slack: number): void {
    const db = this.db;
    const tree = db.features;
    const L = db.windowFrames;
    const W = L * BODY_FRAME_STRIDE;
    const T = p.tables.body;
    const win = p.tables.window;
    const w0 = win[0]!;
    const qWin = this.qWin;
    const QF = this.qFeatures;
    const s = p.support[qi]!;
    this.leaves++;
    for (let pos = tree.begin[node]!; pos < tree.end[node]!; pos++) {
      const f = tree.window[pos]!;
      const cut = this.top.cutoff();
      const r = this.reachCost(p, f, qi);
      if (r > cut) continue;
      const to = (2 * s + db.support[f]!) * 32;
      const lb = rmin * pointBound(QF, qi * FEATURE_STRIDE, tree, pos, T, to, (cut - r + slack) / rmin) - slack;
      this.windowBounds++;
      if (lb + r > cut) continue;
      const dcut = less(cut, r);
      this.evaluations++;
      let d = firstFrameCost(qWin, qi * W, db.firstFrames, f * BODY_FRAME_STRIDE, w0, T, to, dcut);
      if (d > dcut) continue;
      const slot = f & (LOCALIZED_SLOTS - 1);
      const have = this.slotHave[slot]!;
      if (this.slotFrame[slot] !== f) {
        this.slotFrame[slot] = f;
        have.have = 1;
      }
      d = restCostLocalizing(qWin, qi * W, db.frames, f, db.align, f * ALIGN_STRIDE, this.slotWin[slot]!, have, L, win, T, to, d, dcut);
      if (d + r <= cut) this.top.offer(d + r, f, qi);
    }
  }

  /** The reach term of library window f against hand-over start qi. */
  private reachCost(p: Prepared, f: number, qi: number): number {
    return p.reach.weight === 0 ? 0 : reachTerm(p.reach, this.db.reach, f, qi);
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
          const to = (2 * p.support[qi]! + fs) * 32;
          const d = windowCost(this.qWin, qi * W, this.memWin, 0, L, p.tables.window, p.tables.body, to, Infinity);
          this.evaluations++;
          this.top.offer(d + this.reachCost(p, f, qi), f, qi);
        }
      }
    }
    return this.result(p);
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
    this.top.reset(o.alternatives + 1, o.separation * db.rate, o.alternativeBand, db.clipOf);
    this.qReach = localReach(query.reach, this.qAlign, ALIGN_STRIDE, nq, this.qReach);
    this.evaluations = 0;
    this.nodeBounds = 0;
    this.windowBounds = 0;
    this.leaves = 0;
    return {
      nq,
      first: range.first,
      tables,
      windows: this.qWin,
      align: this.qAlign,
      support: this.qSupport,
      ratio,
      ratioMin,
      reach: this.qReach,
    };
  }

  private result(p: Prepared): SearchResult {
    const matches: SearchMatch[] = [];
    const n = this.top.reported();
    for (let j = 0; j < n; j++) {
      const frame = this.top.frame[j]!;
      const qi = this.top.start[j]!;
      matches.push(describeMatch(this.db, p, frame, qi, this.reachCost(p, frame, qi), this.memWin, this.dist));
    }
    const stats: SearchStats = {
      handoverStarts: p.nq,
      pairs: this.db.windowCount * p.nq,
      evaluations: this.evaluations,
      nodeBounds: this.nodeBounds,
      windowBounds: this.windowBounds,
      leavesExpanded: this.leaves,
      nodes: this.db.features.nodeCount,
    };
    return { best: matches[0]!, alternatives: matches.slice(1), stats };
  }
}
