/**
 * Frame windows and the paper's window distance D(W1, W2) (section 3) over typed arrays.
 *
 * Alignment: a window is expressed relative to the root (pelvis) of its FIRST frame, on the ground
 * plane only: translated so that the root's (x, z) is at the origin and turned about +Y so that the
 * root's heading (frame-math.ts headingOf) is 0. Height and tilt are kept, so they still count.
 * Comparing two windows localised this way is the same as aligning the second onto the first by
 * the yaw and the (x, z) translation of their first frames' roots.
 *
 * A localised window is L * BODY_FRAME_STRIDE float64s, frame-major (the body-transform layout),
 * its quaternions renormalised.
 * Nothing here allocates.
 */
import { BODY_COUNT, BODY_FRAME_STRIDE, BODY_STRIDE } from '../character/layout.ts';
import { headingOf } from './frame-math.ts';
import { dcos, dsin } from '../motion/dmath.ts';

// Hot-loop copies of the layout strides as module-local literals: V8 folds these, while it reloads
// imported bindings on every use (measured: about 4x slower in this kernel).
const NB = 16;
const FS = 112;
const BS = 7;
/**
 * acos(x) / sqrt(1 - x) on [0, 1] as a degree-7 polynomial (Abramowitz and Stegun 4.4.46): the
 * kernel's angle 2 sqrt(1 - |d|) acosPoly(|d|) is the geodesic angle to within 4.4e-8 rad, at
 * about a third of the cost of Math.acos. Every use of D (search, brute force, radii,
 * breakdowns) goes through this one formula, so they agree exactly; the bounds' slack
 * (bounds.ts BOUND_SLACK) covers the approximation's shortfall from the exact angle, which the
 * feature bounds (feature-index.ts) bound.
 */
function acosPoly(x: number): number {
  return (
    1.570796305 +
    x * (-0.2145988016 + x * (0.0889789874 + x * (-0.0501743046 + x * (0.030891881 + x * (-0.0170881256 + x * (0.0066700901 + x * -0.0012624911))))))
  );
}

/** Body order in a window's first frame: pelvis, feet (support), trunk, then the limbs. */
const FIRST_FRAME_ORDER = Int32Array.of(0, 12, 15, 2, 1, 3, 10, 13, 11, 14, 4, 7, 5, 8, 6, 9);
if (NB !== BODY_COUNT || FS !== BODY_FRAME_STRIDE || BS !== BODY_STRIDE) {
  throw new Error('Burst.Search: window.ts: the layout strides changed; update NB, FS and BS');
}

/** Floats of an alignment record: cos h, sin h, sin(h/2), cos(h/2), root x, root z. */
export const ALIGN_STRIDE = 6;

/** Writes the alignment record of the frame at `offset` (its pelvis's heading and (x, z)). */
export function alignmentOf(frames: ArrayLike<number>, offset: number, out: Float64Array, oo: number): void {
  const h = headingOf(frames, offset + 3);
  out[oo] = dcos(h);
  out[oo + 1] = dsin(h);
  out[oo + 2] = dsin(h / 2);
  out[oo + 3] = dcos(h / 2);
  out[oo + 4] = frames[offset]!;
  out[oo + 5] = frames[offset + 2]!;
}

/**
 * Localises `frames` frames start .. start+L-1 (frame-major body transforms, BODY_FRAME_STRIDE
 * floats a frame) relative to the alignment record `align` at `ao` (normally that of frame `start`), into
 * out at `oo`.
 */
export function localizeWindow(
  frames: ArrayLike<number>,
  start: number,
  L: number,
  align: Float64Array,
  ao: number,
  out: Float64Array,
  oo: number,
): void {
  const c = align[ao]!;
  const s = align[ao + 1]!;
  const sh = align[ao + 2]!;
  const ch = align[ao + 3]!;
  const rx = align[ao + 4]!;
  const rz = align[ao + 5]!;
  const n = L * FS;
  const src = start * FS;
  for (let k = 0; k < n; k += BS) {
    const dx = frames[src + k]! - rx;
    const dz = frames[src + k + 2]! - rz;
    // Rotation by -h about +Y.
    out[oo + k] = c * dx - s * dz;
    out[oo + k + 1] = frames[src + k + 1]!;
    out[oo + k + 2] = s * dx + c * dz;
    // (0, -sin(h/2), 0, cos(h/2)) * q
    const qx = frames[src + k + 3]!;
    const qy = frames[src + k + 4]!;
    const qz = frames[src + k + 5]!;
    const qw = frames[src + k + 6]!;
    const x = ch * qx - sh * qz;
    const y = ch * qy - sh * qw;
    const z = ch * qz + sh * qx;
    const w = ch * qw + sh * qy;
    // Renormalised in float64: float32 storage leaves |q| off 1 by ~1e-7, which acos near 1 would
    // turn into ~1e-3 rad of false angle and small breaches of the triangle inequality.
    const n = 1 / Math.sqrt(x * x + y * y + z * z + w * w);
    out[oo + k + 3] = x * n;
    out[oo + k + 4] = y * n;
    out[oo + k + 5] = z * n;
    out[oo + k + 6] = w * n;
  }
}

/**
 * D(A, B) between two localised windows of L frames: sum_i win_i sum_b (wp_b |dp| + wo_b angle),
 * with the body weights read from `table` at `to` (BODY_COUNT position weights, then BODY_COUNT
 * orientation weights; see weights.ts). Stops early and returns the partial sum as soon as it
 * exceeds `threshold` (pass Infinity for the full sum): every term is >= 0, so the full sum is then
 * larger still. Equal to restCost(A, ao, B, bo, ..., firstFrameCost(A, ao, B, bo, ...)) bit for bit.
 */
export function windowCost(
  A: Float64Array,
  ao: number,
  B: Float64Array,
  bo: number,
  L: number,
  win: Float64Array,
  table: Float64Array,
  to: number,
  threshold: number,
): number {
  const s0 = firstFrameCost(A, ao, B, bo, win[0]!, table, to, threshold);
  if (s0 > threshold) return s0;
  return restCost(A, ao, B, bo, L, win, table, to, s0, threshold);
}

/**
 * The first-frame term of D, w0 * sum_b (...), between the frames at A[ao] and B[bo] (each a
 * localised first frame: BODY_FRAME_STRIDE float64s). Frame 0 carries the largest window weight:
 * its bodies go heaviest first, and the sum is checked after each, so a poor candidate is usually
 * dropped after a few bodies (the partial value returned then exceeds `threshold`).
 */
export function firstFrameCost(
  A: Float64Array,
  ao: number,
  B: Float64Array,
  bo: number,
  w0: number,
  table: Float64Array,
  to: number,
  threshold: number,
): number {
  let fs = 0;
  for (let k = 0; k < NB; k++) {
    const b = FIRST_FRAME_ORDER[k]!;
    const a = ao + b * BS;
    const c = bo + b * BS;
    const dx = A[a]! - B[c]!;
    const dy = A[a + 1]! - B[c + 1]!;
    const dz = A[a + 2]! - B[c + 2]!;
    let d = A[a + 3]! * B[c + 3]! + A[a + 4]! * B[c + 4]! + A[a + 5]! * B[c + 5]! + A[a + 6]! * B[c + 6]!;
    if (d < 0) d = -d;
    const ang = d >= 1 ? 0 : 2 * Math.sqrt(1 - d) * acosPoly(d);
    fs += table[to + b]! * Math.sqrt(dx * dx + dy * dy + dz * dz) + table[to + NB + b]! * ang;
    if (w0 * fs > threshold) return w0 * fs;
  }
  return w0 * fs;
}

/**
 * Adds frames 1 .. L-1 of D between localised windows A and B to `sum` (the first-frame term),
 * bodies heaviest first, stopping as soon as the running total exceeds `threshold`.
 */
export function restCost(
  A: Float64Array,
  ao: number,
  B: Float64Array,
  bo: number,
  L: number,
  win: Float64Array,
  table: Float64Array,
  to: number,
  sum: number,
  threshold: number,
): number {
  for (let i = 1; i < L; i++) {
    const fo = i * FS;
    const wi = win[i]!;
    let fs = 0;
    for (let k = 0; k < NB; k++) {
      const b = FIRST_FRAME_ORDER[k]!;
      const a = ao + fo + b * BS;
      const c = bo + fo + b * BS;
      const dx = A[a]! - B[c]!;
      const dy = A[a + 1]! - B[c + 1]!;
      const dz = A[a + 2]! - B[c + 2]!;
      let d = A[a + 3]! * B[c + 3]! + A[a + 4]! * B[c + 4]! + A[a + 5]! * B[c + 5]! + A[a + 6]! * B[c + 6]!;
      if (d < 0) d = -d;
      const ang = d >= 1 ? 0 : 2 * Math.sqrt(1 - d) * acosPoly(d);
      fs += table[to + b]! * Math.sqrt(dx * dx + dy * dy + dz * dz) + table[to + NB + b]! * ang;
      if (sum + wi * fs > threshold) return sum + wi * fs;
    }
    sum += wi * fs;
  }
  return sum;
}

/** How many frames of a lazily localised window are done (restCostLocalizing). Reused, not kept. */
export interface LocalizedFrames {
  have: number;
}

/**
 * restCost against a window that is localised only as far as the sum goes: frames of B below
 * `state.have` are ready; each later frame is localised from `frames` (window start `start`,
 * alignment `align` at `alo`) into B just before use, and `state.have` advanced. Gives the same
 * sums as localizeWindow then restCost, bit for bit, but an early exit skips the rest of the work.
 */
export function restCostLocalizing(
  A: Float64Array,
  ao: number,
  frames: ArrayLike<number>,
  start: number,
  align: Float64Array,
  alo: number,
  B: Float64Array,
  state: LocalizedFrames,
  L: number,
  win: Float64Array,
  table: Float64Array,
  to: number,
  sum: number,
  threshold: number,
): number {
  for (let i = 1; i < L; i++) {
    const fo = i * FS;
    if (i >= state.have) {
      localizeWindow(frames, start + i, 1, align, alo, B, fo);
      state.have = i + 1;
    }
    const wi = win[i]!;
    let fs = 0;
    for (let k = 0; k < NB; k++) {
      const b = FIRST_FRAME_ORDER[k]!;
      const a = ao + fo + b * BS;
      const c = fo + b * BS;
      const dx = A[a]! - B[c]!;
      const dy = A[a + 1]! - B[c + 1]!;
      const dz = A[a + 2]! - B[c + 2]!;
      let d = A[a + 3]! * B[c + 3]! + A[a + 4]! * B[c + 4]! + A[a + 5]! * B[c + 5]! + A[a + 6]! * B[c + 6]!;
      if (d < 0) d = -d;
      const ang = d >= 1 ? 0 : 2 * Math.sqrt(1 - d) * acosPoly(d);
      fs += table[to + b]! * Math.sqrt(dx * dx + dy * dy + dz * dz) + table[to + NB + b]! * ang;
      if (sum + wi * fs > threshold) return sum + wi * fs;
    }
    sum += wi * fs;
  }
  return sum;
}

/**
 * Per-body window distances with unit body weights: out[b] = sum_i win_i |dp_b|, out[BODY_COUNT + b]
 * = sum_i win_i angle_b (2 * BODY_COUNT floats at oo). For any body weights, D = sum_b wp_b out[b]
 * + wo_b out[BODY_COUNT + b].
 */
export function windowBodyDistances(
  A: Float64Array,
  ao: number,
  B: Float64Array,
  bo: number,
  L: number,
  win: Float64Array,
  out: Float64Array,
  oo: number,
): void {
  // Body by body, summing in locals (frames in the same order as a frame-major pass, so the sums
  // are the same bit for bit): a few per cent faster than accumulating in `out`.
  for (let b = 0; b < NB; b++) {
    let sp = 0;
    let so = 0;
    for (let i = 0, c = b * BS; i < L; i++, c += FS) {
      const wi = win[i]!;
      const a = ao + c;
      const e = bo + c;
      const dx = A[a]! - B[e]!;
      const dy = A[a + 1]! - B[e + 1]!;
      const dz = A[a + 2]! - B[e + 2]!;
      let d = A[a + 3]! * B[e + 3]! + A[a + 4]! * B[e + 4]! + A[a + 5]! * B[e + 5]! + A[a + 6]! * B[e + 6]!;
      if (d < 0) d = -d;
      const ang = d >= 1 ? 0 : 2 * Math.sqrt(1 - d) * acosPoly(d);
      sp += wi * Math.sqrt(dx * dx + dy * dy + dz * dz);
      so += wi * ang;
    }
    out[oo + b] = sp;
    out[oo + NB + b] = so;
  }
}
