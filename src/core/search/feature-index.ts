/**
 * The feature index: a lower bound on the window distance D (window.ts) that is a distance between
 * small fixed vectors, and a tree of boxes over every library window under it, so that the search
 * (search.ts) bounds whole groups of similar windows at once, wherever in the library they are.
 *
 * The bound. D(Q, C) = sum_b sum_i w_i (wp_b |dp_bi| + wo_b angle_bi), both windows localised
 * (window.ts). For each body, by the triangle inequality for vectors,
 *   sum_i w_i |dp_bi| >= |sum_i w_i p_bi(Q) - sum_i w_i p_bi(C)|,
 * and for rotations, the angle between two rotations is at least |R1 - R2|_F / sqrt(2) (the
 * Frobenius distance of their matrices is 2 sqrt(2) sin(angle / 2)), so
 *   sum_i w_i angle_bi >= |sum_i w_i R_bi(Q) - sum_i w_i R_bi(C)|_F / sqrt(2).
 * A window's features are therefore, per body, the window-weighted sum of its positions (3
 * floats, metres) and of its rotation matrices over sqrt(2) (9 floats): FEATURE_STRIDE floats,
 * body b at b * BODY_FEATURES, and
 *   D(Q, C) >= sum_b wp_b |P_b(Q) - P_b(C)| + wo_b |M_b(Q) - M_b(C)|
 * for any body weights, with the database's window weights (a query with other window weights
 * scales it by the smallest ratio). On the queries the response pipeline sends it is about 0.85
 * of D, and above the final cut-off for all but 0.2 to 0.5 per cent of the pairs.
 *
 * The tree. Built once per database over the library's windows: each node holds the box (per
 * feature, the lowest and highest value over its windows), which bounds every window in it by the
 * distance from the query's features to the box, body by body. A node splits in two halves by
 * the difference of its windows' distances to two centres (two far apart windows, then twice the
 * means of the halves: on the pipeline's queries a fifth fewer bounds than once), under the
 * default weights with both feet raised, down to leaves of at most LEAF windows. Windows are stored in
 * tree order (a leaf's are contiguous). Features are stored as float32: the boxes rounded outward,
 * the windows' own with their largest rounding error per component kept and taken off the bound.
 *
 * Layout: see FeatureTree. Everything is owned by the database; the search only reads it.
 */
import { BODY_COUNT, BODY_FRAME_STRIDE } from '../character/layout.ts';
import { reachBoxes } from './reach.ts';
import { buildWeightTables } from './weights.ts';
import { ALIGN_STRIDE, localizeWindow } from './window.ts';

/** Features per body: 3 position, 9 rotation matrix entries over sqrt(2). */
export const BODY_FEATURES = 12;
/** Features per window. */
export const FEATURE_STRIDE = BODY_COUNT * BODY_FEATURES;
/** Windows per leaf of the tree, at most (8: fewest bounds in all, measured against 4 and 16). */
export const LEAF = 8;
/** Refinements of each split by the means of its two halves. */
const SPLIT_REFINE = 2;
/** Windows a split's centres are found on, at most about (the same bounds as all of them, measured; a third of the build). */
const SPLIT_SAMPLE = 256;

// Hot-loop literals (see window.ts): V8 folds these, imported bindings are reloaded.
const NB = 16;
const BF = 12;
const NF = 192;
const FS = 112;
const BS = 7;
const ROOT_HALF = Math.SQRT1_2;
if (NB !== BODY_COUNT || FS !== BODY_FRAME_STRIDE || NF !== FEATURE_STRIDE) {
  throw new Error('Burst.Search: feature-index.ts: the layout strides changed; update NB, FS and NF');
}

/** Bodies by decreasing default weight, so that a bound passes a cut-off after few of them. */
const BODY_ORDER = Int32Array.of(0, 12, 15, 1, 2, 3, 10, 13, 11, 14, 4, 7, 5, 8, 6, 9);

export interface FeatureTree {
  /** Windows (their first frames, database frame indices) in tree order: windowCount int32s. */
  window: Int32Array;
  /** Their features in the same order, FEATURE_STRIDE float32s each. */
  point: Float32Array;
  /**
   * Per component (BODY_COUNT position, then BODY_COUNT rotation), the largest distance between a
   * window's float64 features and the float32 ones stored: taken off the point bound.
   */
  pointError: Float64Array;
  nodeCount: number;
  /**
   * nodeCount * 2 * FEATURE_STRIDE float32s: per node and feature, the middle of its windows'
   * values and half their range (rounded up so that the box holds every window), interleaved.
   */
  box: Float32Array;
  /** Each node's first child (the second is the next node), or -1 for a leaf. Node 0 is the root. */
  child: Int32Array;
  /** Each node's windows: tree-order positions begin .. end - 1. */
  begin: Int32Array;
  end: Int32Array;
  /**
   * nodeCount * REACH_BOXES * 4: boxes (min x, max x, min z, max z) that hold each node's
   * windows' reaches between them (reach.ts reachBoxes).
   */
  reach: Float64Array;
  /**
   * Each node's extent: the bound's loss to its box, roughly (sum over bodies of the default
   * weights times the half diagonals). The search splits the larger of a node and a set of starts.
   */
  extent: Float64Array;
}

/**
 * Writes the features of the localised window at A[ao] (L frames, window weights `win`) to out at
 * oo (FEATURE_STRIDE float64s). Allocates nothing.
 */
export function windowFeatures(A: Float64Array, ao: number, L: number, win: Float64Array, out: Float64Array, oo: number): void {
  out.fill(0, oo, oo + NF);
  for (let i = 0; i < L; i++) {
    const w = win[i]!;
    const wr = w * ROOT_HALF;
    for (let b = 0; b < NB; b++) {
      const a = ao + i * FS + b * BS;
      const f = oo + b * BF;
      out[f] += w * A[a]!;
      out[f + 1] += w * A[a + 1]!;
      out[f + 2] += w * A[a + 2]!;
      const x = A[a + 3]!, y = A[a + 4]!, z = A[a + 5]!, s = A[a + 6]!;
      out[f + 3] += wr * (1 - 2 * (y * y + z * z));
      out[f + 4] += wr * 2 * (x * y - z * s);
      out[f + 5] += wr * 2 * (x * z + y * s);
      out[f + 6] += wr * 2 * (x * y + z * s);
      out[f + 7] += wr * (1 - 2 * (x * x + z * z));
      out[f + 8] += wr * 2 * (y * z - x * s);
      out[f + 9] += wr * 2 * (x * z - y * s);
      out[f + 10] += wr * 2 * (y * z + x * s);
      out[f + 11] += wr * (1 - 2 * (x * x + y * y));
    }
  }
}

/**
 * The bound from query features Q at qo to every window of node n: per body, the distance to the
 * node's box, weighted by the table at `to` (weights.ts layout); stops once the sum passes `stop`
 * (returning it). Unshrunk: the caller takes off the slack.
 */
export function nodeBound(Q: Float64Array, qo: number, tree: FeatureTree, n: number, table: Float64Array, to: number, stop: number): number {
  return boxBound(Q, qo, ZERO_HALF, 0, tree, n, table, to, stop);
}

/** Half widths of a single point: nodeBound's query box. */
const ZERO_HALF = new Float64Array(NF);

/**
 * The bound from every query in a box of features (middles Q at qo, half widths H at ho, each
 * FEATURE_STRIDE float64s) to every window of node n: per body, the distance between the two
 * boxes, weighted by the table at `to`; stops once the sum passes `stop`. With H all zero it is
 * nodeBound, bit for bit. Unshrunk.
 */
export function boxBound(Q: Float64Array, qo: number, H: Float64Array, ho: number, tree: FeatureTree, n: number, table: Float64Array, to: number, stop: number): number {
  const B = tree.box;
  const no = 2 * n * NF;
  let sum = 0;
  for (let k = 0; k < NB; k++) {
    const b = BODY_ORDER[k]!;
    const q = qo + b * BF;
    const h = ho + b * BF;
    const c = no + 2 * b * BF;
    // How far each feature's gap exceeds the two half widths, doubled without a branch:
    // g + |g| is exactly 2 g or 0 (the clamp's branch was a third of the search's time).
    let pp = 0;
    for (let j = 0; j < 3; j++) {
      const g = Math.abs(Q[q + j]! - B[c + 2 * j]!) - (B[c + 2 * j + 1]! + H[h + j]!);
      const d = g + Math.abs(g);
      pp += d * d;
    }
    let rr = 0;
    for (let j = 3; j < BF; j++) {
      const g = Math.abs(Q[q + j]! - B[c + 2 * j]!) - (B[c + 2 * j + 1]! + H[h + j]!);
      const d = g + Math.abs(g);
      rr += d * d;
    }
    sum += 0.5 * (table[to + b]! * Math.sqrt(pp) + table[to + NB + b]! * Math.sqrt(rr));
    if (sum > stop) return sum;
  }
  return sum;
}

/**
 * The bound from query features Q at qo to the window at tree position pos (its float32 features,
 * less their rounding error), weighted by the table at `to`; stops once past `stop`. Unshrunk.
 */
export function pointBound(Q: Float64Array, qo: number, tree: FeatureTree, pos: number, table: Float64Array, to: number, stop: number): number {
  const P = tree.point;
  const E = tree.pointError;
  const po = pos * NF;
  let sum = 0;
  for (let k = 0; k < NB; k++) {
    const b = BODY_ORDER[k]!;
    const q = qo + b * BF;
    const c = po + b * BF;
    const x = Q[q]! - P[c]!, y = Q[q + 1]! - P[c + 1]!, z = Q[q + 2]! - P[c + 2]!;
    const e0 = Q[q + 3]! - P[c + 3]!, e1 = Q[q + 4]! - P[c + 4]!, e2 = Q[q + 5]! - P[c + 5]!;
    const e3 = Q[q + 6]! - P[c + 6]!, e4 = Q[q + 7]! - P[c + 7]!, e5 = Q[q + 8]! - P[c + 8]!;
    const e6 = Q[q + 9]! - P[c + 9]!, e7 = Q[q + 10]! - P[c + 10]!, e8 = Q[q + 11]! - P[c + 11]!;
    // Summed in pairs: independent chains, not one long one (a fifth faster here).
    const rr = e0 * e0 + e1 * e1 + (e2 * e2 + e3 * e3) + (e4 * e4 + e5 * e5 + (e6 * e6 + e7 * e7)) + e8 * e8;
    const dp = Math.sqrt(x * x + (y * y + z * z)) - E[b]!;
    const dr = Math.sqrt(rr) - E[NB + b]!;
    if (dp > 0) sum += table[to + b]! * dp;
    if (dr > 0) sum += table[to + NB + b]! * dr;
    if (sum > stop) return sum;
  }
  return sum;
}

interface Library {
  frames: Float32Array;
  align: Float64Array;
  clipStart: Int32Array;
  windowFrames: number;
  window: Float64Array;
  /** 2 floats a frame (reach.ts windowReach). */
  reach: Float64Array;
}

/** The weighted distance between two feature vectors (table at `to`): the bound's distance, for the tree's splits. */
export function featureDistance(A: Float64Array, ao: number, B: Float64Array, bo: number, table: Float64Array, to: number): number {
  let sum = 0;
  for (let b = 0; b < NB; b++) {
    const q = ao + b * BF;
    const c = bo + b * BF;
    const x = A[q]! - B[c]!, y = A[q + 1]! - B[c + 1]!, z = A[q + 2]! - B[c + 2]!;
    const e0 = A[q + 3]! - B[c + 3]!, e1 = A[q + 4]! - B[c + 4]!, e2 = A[q + 5]! - B[c + 5]!;
    const e3 = A[q + 6]! - B[c + 6]!, e4 = A[q + 7]! - B[c + 7]!, e5 = A[q + 8]! - B[c + 8]!;
    const e6 = A[q + 9]! - B[c + 9]!, e7 = A[q + 10]! - B[c + 10]!, e8 = A[q + 11]! - B[c + 11]!;
    const rr = e0 * e0 + e1 * e1 + (e2 * e2 + e3 * e3) + (e4 * e4 + e5 * e5 + (e6 * e6 + e7 * e7)) + e8 * e8;
    sum += table[to + b]! * Math.sqrt(x * x + (y * y + z * z)) + table[to + NB + b]! * Math.sqrt(rr);
  }
  return sum;
}

/** A float32 at or above x (fround rounds to nearest; the nudge is over half an ulp). */
function up(x: number): number {
  return Math.fround(x + Math.abs(x) * 2.5e-7 + 1e-30);
}

/**
 * Orders order[a .. e) so that its first half are the windows nearer the first of two centres:
 * two far apart windows, then SPLIT_REFINE times the means of the two halves, all found on at
 * most about SPLIT_SAMPLE of the windows (evenly strided); then every window by the difference of
 * its distances to the two. c1, c2, sums and key are scratch (FEATURE_STRIDE, FEATURE_STRIDE,
 * 2 * FEATURE_STRIDE and windowCount floats).
 */
function splitNode(F: Float64Array, order: Int32Array, a: number, e: number, T: Float64Array, to: number, c1: Float64Array, c2: Float64Array, sums: Float64Array, key: Float64Array): void {
  const stride = Math.ceil((e - a) / SPLIT_SAMPLE);
  const sample: number[] = [];
  for (let k = a; k < e; k += stride) sample.push(order[k]!);
  const ns = sample.length;
  // The mean of the sample, then the window farthest from it, then the one farthest from that.
  c1.fill(0);
  for (const w of sample) for (let j = 0; j < NF; j++) c1[j] += F[w * NF + j]!;
  for (let j = 0; j < NF; j++) c1[j] /= ns;
  const farthest = (from: Float64Array, fo: number): number => {
    let far = sample[0]!;
    let best = -1;
    for (const w of sample) {
      const d = featureDistance(F, w * NF, from, fo, T, to);
      if (d > best) {
        best = d;
        far = w;
      }
    }
    return far;
  };
  const p1 = farthest(c1, 0);
  const p2 = farthest(F, p1 * NF);
  c1.set(F.subarray(p1 * NF, p1 * NF + NF));
  c2.set(F.subarray(p2 * NF, p2 * NF + NF));
  const keyOf = (w: number): number => featureDistance(F, w * NF, c1, 0, T, to) - featureDistance(F, w * NF, c2, 0, T, to);
  // Ties by window order: the tree is the same on every engine.
  const byKey = (x: number, y: number): number => key[x]! - key[y]! || x - y;
  // SPLIT_REFINE times, the means of the two halves (a fifth fewer bounds on the pipeline's
  // queries than none, and fewer than the means of the windows nearer each centre).
  const h = ns >> 1;
  for (let it = 0; it < SPLIT_REFINE; it++) {
    for (const w of sample) key[w] = keyOf(w);
    sample.sort(byKey);
    sums.fill(0);
    for (let k = 0; k < ns; k++) {
      const at = k < h ? 0 : NF;
      for (let j = 0; j < NF; j++) sums[at + j] += F[sample[k]! * NF + j]!;
    }
    for (let j = 0; j < NF; j++) {
      c1[j] = sums[j]! / h;
      c2[j] = sums[NF + j]! / (ns - h);
    }
  }
  for (let k = a; k < e; k++) key[order[k]!] = keyOf(order[k]!);
  order.set(Array.from(order.subarray(a, e)).sort(byKey), a);
}

/**
 * Builds the feature tree over every window of the library (every frame with a whole window left
 * in its clip). Deterministic: ties are broken by window order. Allocates its result and, while it
 * runs, windowCount * FEATURE_STRIDE float64s.
 */
export function buildFeatureTree(lib: Library): FeatureTree {
  const L = lib.windowFrames;
  const starts: number[] = [];
  for (let c = 0; c + 1 < lib.clipStart.length; c++) {
    for (let f = lib.clipStart[c]!; f <= lib.clipStart[c + 1]! - L; f++) starts.push(f);
  }
  const n = starts.length;
  const F = new Float64Array(n * NF);
  const loc = new Float64Array(L * FS);
  for (let k = 0; k < n; k++) {
    const f = starts[k]!;
    localizeWindow(lib.frames, f, L, lib.align, f * ALIGN_STRIDE, loc, 0);
    windowFeatures(loc, 0, L, lib.window, F, k * NF);
  }
  // The index's own weights: the defaults with both feet raised (table 1), as the unique-frame index.
  const T = buildWeightTables(undefined, lib.window).body;
  const to = 1 * 2 * NB;
  const order = new Int32Array(n);
  for (let k = 0; k < n; k++) order[k] = k;
  // Leaves hold more than LEAF / 2 windows, so there are fewer than 2 n / (LEAF / 2) nodes.
  const maxNodes = Math.max(1, Math.ceil((4 * n) / LEAF));
  const child = new Int32Array(maxNodes).fill(-1);
  const begin = new Int32Array(maxNodes);
  const end = new Int32Array(maxNodes);
  const key = new Float64Array(n);
  const c1 = new Float64Array(NF);
  const c2 = new Float64Array(NF);
  const sums = new Float64Array(2 * NF);
  let count = 1;
  end[0] = n;
  // Breadth first: node k's children are allocated together when it is split.
  for (let node = 0; node < count; node++) {
    const a = begin[node]!;
    const e = end[node]!;
    if (e - a <= LEAF) continue;
    splitNode(F, order, a, e, T, to, c1, c2, sums, key);
    const m = a + ((e - a) >> 1);
    child[node] = count;
    begin[count] = a;
    end[count] = m;
    begin[count + 1] = m;
    end[count + 1] = e;
    count += 2;
  }
  const box = new Float32Array(count * 2 * NF);
  const extent = new Float64Array(count);
  const lo = new Float64Array(NF);
  const hi = new Float64Array(NF);
  for (let node = 0; node < count; node++) {
    lo.fill(Infinity);
    hi.fill(-Infinity);
    for (let k = begin[node]!; k < end[node]!; k++) {
      const o = order[k]! * NF;
      for (let j = 0; j < NF; j++) {
        const v = F[o + j]!;
        if (v < lo[j]!) lo[j] = v;
        if (v > hi[j]!) hi[j] = v;
      }
    }
    for (let j = 0; j < NF; j++) {
      const mid = Math.fround((lo[j]! + hi[j]!) / 2);
      box[2 * (node * NF + j)] = mid;
      box[2 * (node * NF + j) + 1] = up(Math.max(hi[j]! - mid, mid - lo[j]!, 0));
    }
    let x = 0;
    for (let b = 0; b < NB; b++) {
      let pp = 0;
      let rr = 0;
      for (let j = 0; j < BF; j++) {
        const h = (hi[b * BF + j]! - lo[b * BF + j]!) / 2;
        if (j < 3) pp += h * h;
        else rr += h * h;
      }
      x += T[to + b]! * Math.sqrt(pp) + T[to + NB + b]! * Math.sqrt(rr);
    }
    extent[node] = x;
  }
  const window = new Int32Array(n);
  const point = new Float32Array(n * NF);
  const pointError = new Float64Array(2 * NB);
  for (let k = 0; k < n; k++) {
    window[k] = starts[order[k]!]!;
    const o = order[k]! * NF;
    for (let j = 0; j < NF; j++) point[k * NF + j] = F[o + j]!;
    for (let b = 0; b < NB; b++) {
      let pp = 0;
      let rr = 0;
      for (let j = 0; j < BF; j++) {
        const d = F[o + b * BF + j]! - point[k * NF + b * BF + j]!;
        if (j < 3) pp += d * d;
        else rr += d * d;
      }
      const p = up(Math.sqrt(pp));
      const r = up(Math.sqrt(rr));
      if (p > pointError[b]!) pointError[b] = p;
      if (r > pointError[NB + b]!) pointError[NB + b] = r;
    }
  }
  const reach = reachBoxes(lib.reach, window, begin, end, count);
  return {
    window,
    point,
    pointError,
    nodeCount: count,
    box,
    child: child.slice(0, count),
    begin: begin.slice(0, count),
    end: end.slice(0, count),
    reach,
    extent,
  };
}
