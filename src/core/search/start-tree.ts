/**
 * The tree of a query's hand-over starts (search.ts): the search bounds groups of starts against
 * the feature tree's nodes (feature-index.ts boxBound) and splits a group only where that pays.
 * Allocates only while a query has more starts than any before it.
 */
import { FEATURE_STRIDE, featureDistance } from './feature-index.ts';

/** The tree of a query's hand-over starts (buildStartTree); node 0 is all of them. */
export interface StartTree {
  /** Per node: the start whose features stand for it, its first child (or -1), its table's offset in `table`. */
  rep: Int32Array;
  child: Int32Array;
  table0: Int32Array;
  /**
   * Per node: the farthest of its starts from rep, under its table (weighted metres): for a group,
   * its size against a library node's extent (SPLIT_RATIO); for a single start, a hair.
   */
  spread: Float64Array;
  /**
   * Per node, FEATURE_STRIDE float64s each: the box of its starts' features, middles in `mid` and
   * half widths (a hair over) in `half`; a single start's own features and zeros.
   */
  mid: Float64Array;
  half: Float64Array;
  begin: Int32Array;
  end: Int32Array;
  /** 3 * 32 body weights: the lower-bound tables of query foot 0, of foot 1, and their least. */
  table: Float64Array;
}

/** An empty tree, for buildStartTree to fill. */
export function newStartTree(): StartTree {
  return {
    rep: new Int32Array(0),
    child: new Int32Array(0),
    table0: new Int32Array(0),
    spread: new Float64Array(0),
    mid: new Float64Array(0),
    half: new Float64Array(0),
    begin: new Int32Array(0),
    end: new Int32Array(0),
    table: new Float64Array(3 * 32),
  };
}

/**
 * Builds into `st` (its buffers reused while large enough) the tree of a query's nq hand-over
 * starts, from their support feet, the query's weight tables T (weights.ts) and their features QF
 * (FEATURE_STRIDE float64s each): halves of the range of starts down to single ones, each under
 * the lower-bound table of its starts' support foot (both feet's least when they differ). A group is bounded by the box of its starts' features (boxBound), which bounds
 * each start's bound from below; the middle one's bound less the farthest of the others from it
 * (a distance, so the triangle inequality holds) was looser (on the pipeline's queries, 12,800
 * -> 11,400 bounds at the same SPLIT_RATIO). The spread still measures a group's size.
 */
export function buildStartTree(st: StartTree, nq: number, support: Uint8Array, T: Float64Array, QF: Float64Array): StartTree {
  if (st.rep.length < 2 * nq) {
    st.rep = new Int32Array(2 * nq);
    st.child = new Int32Array(2 * nq);
    st.table0 = new Int32Array(2 * nq);
    st.spread = new Float64Array(2 * nq);
    st.mid = new Float64Array(2 * nq * FEATURE_STRIDE);
    st.half = new Float64Array(2 * nq * FEATURE_STRIDE);
    st.begin = new Int32Array(2 * nq);
    st.end = new Int32Array(2 * nq);
  }
  // Tables: query foot 0 (weights.ts table 0), query foot 1 (table 3), the least of the two.
  for (let c = 0; c < 32; c++) {
    st.table[c] = T[c]!;
    st.table[32 + c] = T[3 * 32 + c]!;
    st.table[64 + c] = Math.min(T[c]!, T[3 * 32 + c]!);
  }
  let count = 1;
  st.begin[0] = 0;
  st.end[0] = nq;
  for (let k = 0; k < count; k++) {
    const a = st.begin[k]!;
    const e = st.end[k]!;
    const rep = (a + e - 1) >> 1;
    st.rep[k] = rep;
    const foot = support[rep]!;
    let same = true;
    for (let i = a; i < e; i++) if (support[i]! !== foot) same = false;
    const to = (same ? foot : 2) * 32;
    st.table0[k] = to;
    let spread = 0;
    for (let i = a; i < e; i++) {
      const d = featureDistance(QF, rep * FEATURE_STRIDE, QF, i * FEATURE_STRIDE, st.table, to);
      if (d > spread) spread = d;
    }
    // A hair over, so that rounding never makes the bound of a start too high.
    st.spread[k] = spread * (1 + 1e-12) + 1e-12;
    const mo = k * FEATURE_STRIDE;
    if (e - a === 1) {
      st.mid.set(QF.subarray(a * FEATURE_STRIDE, (a + 1) * FEATURE_STRIDE), mo);
      st.half.fill(0, mo, mo + FEATURE_STRIDE);
    } else {
      for (let j = 0; j < FEATURE_STRIDE; j++) {
        let lo = Infinity;
        let hi = -Infinity;
        for (let i = a; i < e; i++) {
          const v = QF[i * FEATURE_STRIDE + j]!;
          if (v < lo) lo = v;
          if (v > hi) hi = v;
        }
        const m = (lo + hi) / 2;
        st.mid[mo + j] = m;
        st.half[mo + j] = Math.max(hi - m, m - lo) * (1 + 1e-12) + 1e-12;
      }
    }
    st.child[k] = -1;
    if (e - a > 1) {
      const m = (a + e) >> 1;
      st.child[k] = count;
      st.begin[count] = a;
      st.end[count] = m;
      st.begin[count + 1] = m;
      st.end[count + 1] = e;
      count += 2;
    }
  }
  return st;
}
