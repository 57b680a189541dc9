/**
 * The final blend (paper section 4): simulation 2 layered over the found clip. Over the
 * transition's K + 1 frames every rotation, the root's and each joint's, is slerped from the
 * simulation toward the clip's frame at the same time with the weight k / K; the horizontal root
 * error at the last frame is spread linearly (frame k gets k / K of it), and the root's height is
 * set from the blended posture: the lowest point of the blended body lies where the simulation's
 * and the clip's lowest points blend to (so a body turning from lying to standing is not held in
 * the air at the simulation's pelvis height, and does not sink). Frame K equals the clip's frame
 * exactly. Poses in the POSE layout of ../character/layout.ts.
 *
 * Both tracks are made hemisphere-continuous first (q and -q are the same rotation; captured and
 * simulated tracks flip between them) and, per rotation, the clip's track takes the one sign that
 * is closest to the simulation's over the whole transition, so the slerp follows one arc from the
 * first frame to the last instead of jumping to the other arc where the two differ by about pi.
 */
import { BODY_FRAME_STRIDE, JOINT_COUNT, POSE_JOINT_ROT, POSE_ROOT_POS, POSE_ROOT_ROT, POSE_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import { computeBodyTransforms } from '../motion/fk.ts';
import { quatAngleBetween, quatSlerp, quatSlerpArc } from '../motion/quat.ts';
import { frameLowestY } from './quality.ts';

/** Offsets in a pose of its 1 + JOINT_COUNT quaternions: the root's, then each joint's. */
export const POSE_QUATS: readonly number[] = [POSE_ROOT_ROT, ...Array.from({ length: JOINT_COUNT }, (_, j) => POSE_JOINT_ROT + 4 * j)];

/**
 * Flips, in place, every quaternion of `frames` poses whose dot product with the same rotation in
 * the frame before is negative, so that each rotation's track stays in one hemisphere.
 */
export function makeContinuous(poses: Float32Array, frames: number, offset = 0): void {
  for (const q of POSE_QUATS) {
    for (let k = 1; k < frames; k++) {
      const a = offset + (k - 1) * POSE_STRIDE + q, b = offset + k * POSE_STRIDE + q;
      if (poses[a]! * poses[b]! + poses[a + 1]! * poses[b + 1]! + poses[a + 2]! * poses[b + 2]! + poses[a + 3]! * poses[b + 3]! < 0) {
        for (let c = 0; c < 4; c++) poses[b + c] = -poses[b + c]!;
      }
    }
  }
}

/**
 * Negates, in place, each rotation's whole track in `b` whose weighted dot products with `a`'s over
 * the frames sum below zero (weights(k), default 1): one sign per rotation for the whole track, so
 * that a continuous `b` stays continuous and lies on the side of `a` the slerp should take.
 */
export function alignSigns(a: Float32Array, b: Float32Array, frames: number, weight: (k: number) => number = () => 1): void {
  for (const q of POSE_QUATS) {
    let s = 0;
    for (let k = 0; k < frames; k++) {
      const o = k * POSE_STRIDE + q;
      s += weight(k) * (a[o]! * b[o]! + a[o + 1]! * b[o + 1]! + a[o + 2]! * b[o + 2]! + a[o + 3]! * b[o + 3]!);
    }
    if (s >= 0) continue;
    for (let k = 0; k < frames; k++) {
      const o = k * POSE_STRIDE + q;
      for (let c = 0; c < 4; c++) b[o + c] = -b[o + c]!;
    }
  }
}

const _one = new Float32Array(BODY_FRAME_STRIDE);

/** Lowest point (metres) of a pose's bodies. */
export function poseLowestY(def: CharacterDefinition, poses: Float32Array, o: number): number {
  computeBodyTransforms(def, poses.subarray(o, o + POSE_STRIDE), 1, _one);
  return frameLowestY(def, _one, 0);
}

/** Ease-in/ease-out weight on [0, 1]: 3u^2 - 2u^3 (zero slope at both ends). */
export function easeInOut(u: number): number {
  const x = u < 0 ? 0 : u > 1 ? 1 : u;
  return x * x * (3 - 2 * x);
}

/** The final blend's weight of the clip at frame k of K (blendTransition): 0 for the first `hold` frames (at most K - 1), then easing to 1 at K. */
export function blendWeight(k: number, K: number, hold: number): number {
  const h = Math.max(0, Math.min(K - 1, Math.floor(hold)));
  return easeInOut(k <= h ? 0 : (k - h) / (K - h));
}

/**
 * Writes K + 1 blended poses into `out` (frame-major). `sim` and `clip` hold K + 1 poses each:
 * simulation 2 from the impact to the hand-over, and the found clip (already placed in the world)
 * over the same times, ending at its match frame. The first `hold` frames (at most K - 1) are the
 * simulation's, and the weight eases from 0 at frame `hold` to 1 at K (easeInOut, zero slope at
 * both ends: the result leaves simulation 2 and joins the found clip without a velocity jump,
 * where a linear weight adds (clip - simulation) / T to the velocity at both splices; measured on
 * the quality grid of 96: the root's peak speed in the transition 3.09 -> 2.87 m/s, the delay rule's
 * alike pairs 5 -> 4). Neither input is modified.
 */
export function blendTransition(def: CharacterDefinition, sim: Float32Array, clip: Float32Array, frames: number, out: Float32Array, hold = 0): void {
  if (frames < 2) throw new Error(`Burst.Blend: a transition needs at least 2 frames, got ${frames}`);
  const K = frames - 1;
  const last = K * POSE_STRIDE;
  const s = sim.slice(0, frames * POSE_STRIDE);
  const c = clip.slice(0, frames * POSE_STRIDE);
  makeContinuous(s, frames);
  makeContinuous(c, frames);
  // The sign that matters most is where the clip weighs most: the end of the transition.
  alignSigns(s, c, frames, (k) => k / K);
  const ex = c[last + POSE_ROOT_POS]! - s[last + POSE_ROOT_POS]!;
  const ez = c[last + POSE_ROOT_POS + 2]! - s[last + POSE_ROOT_POS + 2]!;
  for (let k = 0; k <= K; k++) {
    const w = blendWeight(k, K, hold);
    const o = k * POSE_STRIDE;
    for (const q of POSE_QUATS) quatSlerpArc(s, o + q, c, o + q, w, out, o + q);
    out[o + POSE_ROOT_POS] = s[o + POSE_ROOT_POS]! + w * ex;
    out[o + POSE_ROOT_POS + 2] = s[o + POSE_ROOT_POS + 2]! + w * ez;
    if (k === 0 || k === K) {
      out[o + POSE_ROOT_POS + 1] = s[o + POSE_ROOT_POS + 1]! + w * (c[o + POSE_ROOT_POS + 1]! - s[o + POSE_ROOT_POS + 1]!);
      continue;
    }
    // Height from the posture: the blended body's lowest point where the two lowest points blend to.
    const target = (1 - w) * poseLowestY(def, s, o) + w * poseLowestY(def, c, o);
    out[o + POSE_ROOT_POS + 1] = 0;
    out[o + POSE_ROOT_POS + 1] = target - poseLowestY(def, out, o);
  }
  // The first frame is the simulation's and the last the clip's, bit for bit (slerp at w = 0, 1
  // reaches them only up to rounding, and the sign flips above).
  out.set(sim.subarray(0, POSE_STRIDE), 0);
  out.set(clip.subarray(last, last + POSE_STRIDE), last);
}

/**
 * The attacker after the impact (paper section 5): it follows its simulation for `follow` frames,
 * then blends back to its own clip over `back` frames (weights linear in time), then plays the
 * clip. `sim` and `clip` hold `frames` poses each from the impact; writes `frames` poses to `out`.
 */
export function blendAttacker(sim: Float32Array, clip: Float32Array, frames: number, follow: number, back: number, out: Float32Array): void {
  const s = sim.slice(0, frames * POSE_STRIDE);
  const c = clip.slice(0, frames * POSE_STRIDE);
  makeContinuous(s, frames);
  makeContinuous(c, frames);
  const lo = follow, hi = Math.min(frames - 1, follow + back);
  alignSigns(s, c, frames, (k) => (k >= lo && k <= hi ? 1 : 0));
  for (let k = 0; k < frames; k++) {
    const o = k * POSE_STRIDE;
    const w = k <= follow ? 0 : Math.min(1, (k - follow) / Math.max(1, back));
    if (w === 0) {
      out.set(sim.subarray(o, o + POSE_STRIDE), o);
      continue;
    }
    if (w === 1) {
      out.set(clip.subarray(o, o + POSE_STRIDE), o);
      continue;
    }
    for (let a = 0; a < 3; a++) out[o + a] = (1 - w) * s[o + a]! + w * c[o + a]!;
    for (const q of POSE_QUATS) quatSlerpArc(s, o + q, c, o + q, w, out, o + q);
  }
}

/**
 * Limits, in place, how fast any rotation of `frames` poses turns between consecutive frames to
 * `maxStep` radians (the fastest a viewer should see: a limb that a blow whips faster reads as a
 * pop): a forward pass pulls each frame toward the one before, a backward pass toward the one
 * after, so the first and last frames stay exact. `forwardOnly`: the forward pass alone, over every
 * frame after the first (each frame then depends on those before it alone). Returns the largest
 * step it found, radians.
 */
export function limitRotationSpeed(poses: Float32Array, frames: number, maxStep: number, forwardOnly = false): number {
  let worst = 0;
  // Turns frame `to`'s rotation q toward frame `from`'s until it is at most maxStep away.
  const pull = (from: number, to: number, q: number) => {
    const ang = quatAngleBetween(poses, from * POSE_STRIDE + q, poses, to * POSE_STRIDE + q);
    if (ang > maxStep) quatSlerp(poses, from * POSE_STRIDE + q, poses, to * POSE_STRIDE + q, maxStep / ang, poses, to * POSE_STRIDE + q);
    return ang;
  };
  for (const q of POSE_QUATS) {
    if (forwardOnly) {
      for (let k = 1; k < frames; k++) worst = Math.max(worst, pull(k - 1, k, q));
      continue;
    }
    for (let k = 1; k < frames - 1; k++) worst = Math.max(worst, pull(k - 1, k, q));
    for (let k = frames - 2; k >= 1; k--) pull(k + 1, k, q);
  }
  return worst;
}

/** How many times limitRootSpeed repeats its forward and backward passes at most. */
const ROOT_LIMIT_PASSES = 8;

/**
 * Limits, in place, how far the root moves between consecutive frames of `frames` poses to
 * `maxStep` metres, or, where any of the `own` tracks (the same frames: simulation 2, the found
 * clip) moves its own root farther between the two frames, to that plus `ownSlack` (a body the
 * blow throws at 6 m/s moves that fast, and the blend's correction on top of it: held to 4.5 m/s,
 * the limit dragged the root behind for the whole transition and left the rest for a 0.9 m jump
 * in its first frame), by the same forward and backward passes as limitRotationSpeed: the first
 * and last frames stay exact.
 */
export function limitRootSpeed(poses: Float32Array, frames: number, maxStep: number, own: readonly Float32Array[] = [], ownSlack = 0): void {
  const step = (p: Float32Array, a: number, b: number) => {
    const x = p[b]! - p[a]!, y = p[b + 1]! - p[a + 1]!, z = p[b + 2]! - p[a + 2]!;
    // Not Math.hypot: its last bit differs between JavaScript engines, and the frames must not.
    return Math.sqrt(x * x + y * y + z * z);
  };
  const allowed = new Float64Array(frames).fill(maxStep);
  for (const t of own) for (let k = 1; k < frames; k++) allowed[k] = Math.max(allowed[k]!, step(t, (k - 1) * POSE_STRIDE, k * POSE_STRIDE) + ownSlack);
  let moved = false;
  const pull = (from: number, to: number) => {
    const a = from * POSE_STRIDE, b = to * POSE_STRIDE;
    const d = step(poses, a, b), most = allowed[Math.max(from, to)]!;
    if (d <= most) return;
    for (let c = 0; c < 3; c++) poses[b + c] = poses[a + c]! + ((poses[b + c]! - poses[a + c]!) * most) / d;
    moved = true;
  };
  // The backward pass can lengthen a step the forward pass shortened (the first, next to the fixed
  // frame): the passes repeat until neither moves a frame (or ROOT_LIMIT_PASSES times).
  for (let pass = 0; pass < ROOT_LIMIT_PASSES; pass++) {
    moved = false;
    for (let k = 1; k < frames - 1; k++) pull(k - 1, k);
    for (let k = frames - 2; k >= 1; k--) pull(k + 1, k);
    if (!moved) break;
  }
}
