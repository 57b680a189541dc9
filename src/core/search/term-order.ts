/**
 * The order in which the search's early-exit kernel (window.ts orderedCost) takes the L * BODY_COUNT
 * terms of D: largest expected contribution first, so that a poor candidate passes the cut-off
 * after as few terms as possible. A term is one (window frame i, body b) pair, position and
 * orientation together; its expected contribution is w_i (wp_b mp_ib + wo_b mo_ib), where mp and
 * mo are the mean unit position (metres) and orientation (radians) distances of that term between
 * sampled pairs of the database's kept windows (termScale, built once per database). On the
 * recorded pipeline queries this takes about a third fewer terms than frame by frame, heaviest
 * bodies first (the chest and abdomen lead: the pelvis's first-frame position is 0 in every
 * localised window).
 */
import { BODY_COUNT, BODY_FRAME_STRIDE, BODY_STRIDE } from '../character/layout.ts';
import { ALIGN_STRIDE, localizeWindow } from './window.ts';

/** Kept windows sampled per side for termScale (so at most this squared pairs). */
const SCALE_SAMPLE = 48;

/**
 * Mean unit distances per term between sampled pairs of kept windows: 2 * L * BODY_COUNT float64s,
 * position (metres) for (i, b) at i * BODY_COUNT + b, then orientation (radians) at
 * L * BODY_COUNT + i * BODY_COUNT + b. Deterministic (evenly strided sample). Allocates its result.
 */
export function buildTermScale(
  frames: Float32Array,
  align: Float64Array,
  clusterStart: Int32Array,
  clusterCount: number,
  L: number,
): Float64Array {
  const n = Math.min(SCALE_SAMPLE, clusterCount);
  const W = L * BODY_FRAME_STRIDE;
  const win = new Float64Array(n * W);
  for (let k = 0; k < n; k++) {
    const s = clusterStart[Math.floor((k * clusterCount) / n)]!;
    localizeWindow(frames, s, L, align, s * ALIGN_STRIDE, win, k * W);
  }
  const out = new Float64Array(2 * L * BODY_COUNT);
  const NT = L * BODY_COUNT;
  let pairs = 0;
  for (let a = 0; a < n; a++) {
    for (let c = a + 1; c < n; c++) {
      pairs++;
      for (let i = 0; i < L; i++) {
        for (let b = 0; b < BODY_COUNT; b++) {
          const x = a * W + i * BODY_FRAME_STRIDE + b * BODY_STRIDE;
          const y = c * W + i * BODY_FRAME_STRIDE + b * BODY_STRIDE;
          const dx = win[x]! - win[y]!;
          const dy = win[x + 1]! - win[y + 1]!;
          const dz = win[x + 2]! - win[y + 2]!;
          let d = win[x + 3]! * win[y + 3]! + win[x + 4]! * win[y + 4]! + win[x + 5]! * win[y + 5]! + win[x + 6]! * win[y + 6]!;
          if (d < 0) d = -d;
          out[i * BODY_COUNT + b]! += Math.sqrt(dx * dx + dy * dy + dz * dz);
          out[NT + i * BODY_COUNT + b]! += d >= 1 ? 0 : 2 * Math.acos(d);
        }
      }
    }
  }
  // A library of one kept window gives no pair: fall back to equal scales (weights alone order).
  for (let k = 0; k < 2 * NT; k++) out[k] = pairs > 0 ? out[k]! / pairs : 1;
  return out;
}

/**
 * One kernel term list: for term k (largest expected contribution first), its offset into a
 * localised window (frame i * BODY_FRAME_STRIDE + body b * BODY_STRIDE), its frame i, and its
 * position and orientation weights with the window weight folded in (w_i wp_b, w_i wo_b).
 */
export interface TermList {
  offset: Int32Array;
  frame: Int32Array;
  wPos: Float64Array;
  wOri: Float64Array;
  /** Scratch: expected contributions, for the sort. */
  key: Float64Array;
}

export function createTermList(L: number): TermList {
  const n = L * BODY_COUNT;
  return { offset: new Int32Array(n), frame: new Int32Array(n), wPos: new Float64Array(n), wOri: new Float64Array(n), key: new Float64Array(n) };
}

/**
 * Fills `out` for the body-weight table at `to` of `table` (weights.ts layout) and the window
 * weights `win`: every term, largest w_i (wp_b mp_ib + wo_b mo_ib) first (ties: earlier frame,
 * then lower body index). Allocates nothing.
 */
export function fillTermList(termScale: Float64Array, table: Float64Array, to: number, win: Float64Array, out: TermList): void {
  const L = win.length;
  const NT = L * BODY_COUNT;
  const { offset, frame, wPos, wOri, key } = out;
  for (let i = 0; i < L; i++) {
    for (let b = 0; b < BODY_COUNT; b++) {
      const k = i * BODY_COUNT + b;
      const wp = win[i]! * table[to + b]!;
      const wo = win[i]! * table[to + BODY_COUNT + b]!;
      const v = wp * termScale[k]! + wo * termScale[NT + k]!;
      // Insertion sort, descending by expected contribution; stable, so ties keep (i, b) order.
      let j = k;
      while (j > 0 && key[j - 1]! < v) {
        key[j] = key[j - 1]!;
        offset[j] = offset[j - 1]!;
        frame[j] = frame[j - 1]!;
        wPos[j] = wPos[j - 1]!;
        wOri[j] = wOri[j - 1]!;
        j--;
      }
      key[j] = v;
      offset[j] = i * BODY_FRAME_STRIDE + b * BODY_STRIDE;
      frame[j] = i;
      wPos[j] = wp;
      wOri[j] = wo;
    }
  }
}
