/**
 * The final blend (paper section 4): simulation 2 layered over the found clip. Over the
 * transition's K + 1 frames, the root position error at the last frame is spread linearly
 * (frame k gets k / K of it) and every rotation, the root's and each joint's, is slerped from the
 * simulation toward the clip's frame at the same time with the weight k / K. Frame K therefore
 * equals the clip's frame exactly. Poses in the POSE layout of ../character/layout.ts.
 */
import { JOINT_COUNT, POSE_JOINT_ROT, POSE_ROOT_POS, POSE_ROOT_ROT, POSE_STRIDE } from '../character/layout.ts';
import { quatSlerp } from '../motion/quat.ts';

/**
 * Writes K + 1 blended poses into `out` (frame-major). `sim` and `clip` hold K + 1 poses each:
 * simulation 2 from the impact to the hand-over, and the found clip (already placed in the world)
 * over the same times, ending at its match frame.
 */
export function blendTransition(sim: Float32Array, clip: Float32Array, frames: number, out: Float32Array): void {
  if (frames < 2) throw new Error(`Burst.Blend: a transition needs at least 2 frames, got ${frames}`);
  const K = frames - 1;
  const last = K * POSE_STRIDE;
  const ex = clip[last + POSE_ROOT_POS]! - sim[last + POSE_ROOT_POS]!;
  const ey = clip[last + POSE_ROOT_POS + 1]! - sim[last + POSE_ROOT_POS + 1]!;
  const ez = clip[last + POSE_ROOT_POS + 2]! - sim[last + POSE_ROOT_POS + 2]!;
  for (let k = 0; k <= K; k++) {
    const w = k / K;
    const o = k * POSE_STRIDE;
    out[o + POSE_ROOT_POS] = sim[o + POSE_ROOT_POS]! + w * ex;
    out[o + POSE_ROOT_POS + 1] = sim[o + POSE_ROOT_POS + 1]! + w * ey;
    out[o + POSE_ROOT_POS + 2] = sim[o + POSE_ROOT_POS + 2]! + w * ez;
    quatSlerp(sim, o + POSE_ROOT_ROT, clip, o + POSE_ROOT_ROT, w, out, o + POSE_ROOT_ROT);
    for (let j = 0; j < JOINT_COUNT; j++) {
      const q = o + POSE_JOINT_ROT + 4 * j;
      quatSlerp(sim, q, clip, q, w, out, q);
    }
  }
  // The last frame is the clip's, bit for bit (slerp at w = 1 only reaches it up to rounding).
  out.set(clip.subarray(last, last + POSE_STRIDE), last);
}

/**
 * The attacker after the impact (paper section 5): it follows its simulation for `follow` frames,
 * then blends back to its own clip over `back` frames (weights linear in time), then plays the
 * clip. `sim` and `clip` hold `frames` poses each from the impact; writes `frames` poses to `out`.
 */
export function blendAttacker(sim: Float32Array, clip: Float32Array, frames: number, follow: number, back: number, out: Float32Array): void {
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
    for (let a = 0; a < 3; a++) out[o + a] = (1 - w) * sim[o + a]! + w * clip[o + a]!;
    quatSlerp(sim, o + POSE_ROOT_ROT, clip, o + POSE_ROOT_ROT, w, out, o + POSE_ROOT_ROT);
    for (let j = 0; j < JOINT_COUNT; j++) {
      const q = o + POSE_JOINT_ROT + 4 * j;
      quatSlerp(sim, q, clip, q, w, out, q);
    }
  }
}
