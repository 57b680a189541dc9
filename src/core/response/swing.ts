/**
 * Swing feet for the final blend. Where the found clip has a foot in the air (a step under way)
 * while simulation 2 has it on the ground, the blend moves that foot from the simulation's place
 * toward the clip's with its sole still on the floor: a foot dragged along the ground. Here the
 * foot is lifted, by two-bone IK (feet.ts), to at least the clip's own swing height at that
 * moment, so the step the clip takes is a step in the result too. The lift rises and falls no
 * faster than SWING_LIFT_RATE and is zero at the first and last frames, so those stay exact.
 */
import { BODY_FRAME_STRIDE, BODY_STRIDE, POSE_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import { computeBodyTransforms } from '../motion/fk.ts';
import { twoBoneIk, type Leg } from './ik.ts';
import { bodyLowestY } from './quality.ts';

/** A clip's foot is in its swing while its sole is higher than this above the ground, metres. */
export const SWING_HEIGHT = 0.03;
/** Largest change of the lift between two frames, metres (1.5 m/s at 60 fps). */
export const SWING_LIFT_RATE = 0.025;

const FEET: readonly { leg: Leg; foot: number }[] = [{ leg: 'right', foot: 12 }, { leg: 'left', foot: 15 }];
const _target = new Float64Array(3);

/**
 * Lifts, in place, each foot of `frames` poses whose sole is below the sole of the same foot in
 * `clip` (the found clip placed over the same frames) where the clip's foot swings (sole above
 * SWING_HEIGHT). Frames 0 and frames - 1 are not written. Returns the largest lift, metres.
 */
export function liftSwingFeet(def: CharacterDefinition, poses: Float32Array, clip: Float32Array, frames: number): number {
  if (frames < 3) return 0;
  const pb = new Float32Array(frames * BODY_FRAME_STRIDE);
  const cb = new Float32Array(frames * BODY_FRAME_STRIDE);
  computeBodyTransforms(def, poses, frames, pb);
  computeBodyTransforms(def, clip, frames, cb);
  const need = new Float64Array(frames);
  const lift = new Float64Array(frames);
  let most = 0;
  for (const { leg, foot } of FEET) {
    let any = false;
    for (let k = 0; k < frames; k++) {
      const hc = bodyLowestY(def, cb, k * BODY_FRAME_STRIDE, foot);
      const hp = bodyLowestY(def, pb, k * BODY_FRAME_STRIDE, foot);
      need[k] = hc > SWING_HEIGHT && k > 0 && k < frames - 1 ? Math.max(0, hc - hp) : 0;
      if (need[k]! > 0) any = true;
    }
    if (!any) continue;
    // The smallest lift profile at or above the need that changes by at most the rate a frame and
    // is zero at both ends: a tent envelope, capped by the ramps from the ends.
    for (let k = 0; k < frames; k++) {
      let l = 0;
      for (let j = 1; j < frames - 1; j++) if (need[j]! > 0) l = Math.max(l, need[j]! - SWING_LIFT_RATE * Math.abs(j - k));
      lift[k] = Math.min(l, SWING_LIFT_RATE * k, SWING_LIFT_RATE * (frames - 1 - k));
    }
    for (let k = 1; k < frames - 1; k++) {
      if (!(lift[k]! > 0)) continue;
      const o = k * BODY_FRAME_STRIDE + foot * BODY_STRIDE;
      _target[0] = pb[o]!;
      _target[1] = pb[o + 1]! + lift[k]!;
      _target[2] = pb[o + 2]!;
      twoBoneIk(def, poses, k * POSE_STRIDE, leg, _target);
      most = Math.max(most, lift[k]!);
    }
  }
  return most;
}
