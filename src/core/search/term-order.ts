/**
 * Orders for the search's bounds and kernel: the 32 components of D (per body, position and
 * orientation) and the bodies, by decreasing expected contribution w_c * scale_c, so that a poor
 * candidate passes the cut-off after as few of them as possible. The scales are mean unit distances
 * between sampled pairs of the database's kept windows (termScale: per window frame and body,
 * built once per database; componentScale sums them over the window).
 */
import { BODY_COUNT, BODY_FRAME_STRIDE, BODY_STRIDE } from '../character/layout.ts';
import { ALIGN_STRIDE, localizeWindow } from './window.ts';
import { dacos } from '../motion/dmath.ts';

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
          out[NT + i * BODY_COUNT + b]! += d >= 1 ? 0 : 2 * dacos(d);
        }
      }
    }
  }
  // A library of one kept window gives no pair: fall back to equal scales (weights alone order).
  for (let k = 0; k < 2 * NT; k++) out[k] = pairs > 0 ? out[k]! / pairs : 1;
  return out;
}

/**
 * Mean unit distance of each of D's 32 components (body position, metres, then orientation,
 * radians; summed over the window with weights `win`) from a termScale: out[c] for c < BODY_COUNT
 * is sum_i win_i mp_ic, out[BODY_COUNT + b] sum_i win_i mo_ib. Allocates nothing.
 */
export function componentScale(termScale: Float64Array, win: Float64Array, out: Float64Array): void {
  const L = win.length;
  const NT = L * BODY_COUNT;
  for (let b = 0; b < BODY_COUNT; b++) {
    let p = 0;
    let o = 0;
    for (let i = 0; i < L; i++) {
      p += win[i]! * termScale[i * BODY_COUNT + b]!;
      o += win[i]! * termScale[NT + i * BODY_COUNT + b]!;
    }
    out[b] = p;
    out[BODY_COUNT + b] = o;
  }
}

/**
 * Fills `out` with the BODY_COUNT bodies by decreasing expected contribution to D under the table
 * at `to` (wp_b scale_b + wo_b scale_{BODY_COUNT + b}, scale from componentScale; ties by body
 * index), the order of window.ts bodyMajorCost. `key` is BODY_COUNT scratch floats.
 */
export function fillBodyOrder(table: Float64Array, to: number, scale: Float64Array, out: Int32Array, key: Float64Array): void {
  for (let b = 0; b < BODY_COUNT; b++) {
    const v = table[to + b]! * scale[b]! + table[to + BODY_COUNT + b]! * scale[BODY_COUNT + b]!;
    let k = b;
    while (k > 0 && key[k - 1]! < v) {
      key[k] = key[k - 1]!;
      out[k] = out[k - 1]!;
      k--;
    }
    key[k] = v;
    out[k] = b;
  }
}
