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
import { quatSlerp } from '../motion/quat.ts';
import { twoBoneIk, type Leg } from './ik.ts';
import { bodyLowestY } from './quality.ts';

/** A clip's foot is in its swing while its sole is higher than this above the ground, metres. */
export const SWING_HEIGHT = 0.03;
/** Largest change of the lift between two frames, metres (1.5 m/s at 60 fps). */
export const SWING_LIFT_RATE = 0.025;

/** A foot the blend moves more than this from simulation 2's between two frames is dragged, metres (0.24 m/s at 60 fps). */
export const DRAG_STEP = 0.004;

const FEET: readonly { leg: Leg; foot: number }[] = [{ leg: 'right', foot: 12 }, { leg: 'left', foot: 15 }];
const _target = new Float64Array(3);

/**
 * Lifts, in place, each foot of `frames` poses (the blend of `sim` into `clip`, the found clip
 * placed over the same frames, at the clip's weight `weight(k)`) whose sole is below where the
 * blend takes it, where the clip's foot swings (sole above SWING_HEIGHT): the sole's height blended
 * as the posture is, (1 - w) of the simulation's plus w of the clip's. So a foot the simulation
 * keeps on the ground stays there while the blend has hardly begun (lifted to the clip's full
 * swing from the first frame, a planted foot rose 5 cm off the floor in two frames at the impact
 * and hovered there), and follows the clip's step as the clip takes over; but a foot the blend
 * moves away from simulation 2's faster than DRAG_STEP a frame is lifted to the clip's whole swing, as a
 * step, one foot at a time (the clip's lower foot keeps the blended height where both swing). Frames
 * 0 and frames - 1 are not written. Returns the largest lift, metres.
 */
export function liftSwingFeet(
  def: CharacterDefinition, poses: Float32Array, clip: Float32Array, frames: number, sim: Float32Array, weight: (k: number) => number,
): number {
  if (frames < 3) return 0;
  const pb = new Float32Array(frames * BODY_FRAME_STRIDE);
  const cb = new Float32Array(frames * BODY_FRAME_STRIDE);
  const sb = new Float32Array(frames * BODY_FRAME_STRIDE);
  computeBodyTransforms(def, poses, frames, pb);
  computeBodyTransforms(def, clip, frames, cb);
  computeBodyTransforms(def, sim, frames, sb);
  // Per foot and frame: the lift to where the blend takes the sole, and to the clip's whole swing.
  const blended = [new Float64Array(frames), new Float64Array(frames)];
  const full = [new Float64Array(frames), new Float64Array(frames)];
  const clipSole = [new Float64Array(frames), new Float64Array(frames)];
  for (let f = 0; f < 2; f++) {
    const foot = FEET[f]!.foot;
    for (let k = 1; k < frames - 1; k++) {
      const hc = (clipSole[f]![k] = bodyLowestY(def, cb, k * BODY_FRAME_STRIDE, foot));
      if (!(hc > SWING_HEIGHT)) continue;
      const hp = bodyLowestY(def, pb, k * BODY_FRAME_STRIDE, foot);
      const w = weight(k);
      blended[f]![k] = Math.max(0, (1 - w) * bodyLowestY(def, sb, k * BODY_FRAME_STRIDE, foot) + w * hc - hp);
      // A foot the blend drags along the ground (away from simulation 2's) is lifted to the clip's
      // whole swing, as the clip's step.
      const o0 = (k - 1) * BODY_FRAME_STRIDE + foot * BODY_STRIDE, o1 = (k + 1) * BODY_FRAME_STRIDE + foot * BODY_STRIDE;
      const dx = pb[o1]! - sb[o1]! - (pb[o0]! - sb[o0]!), dz = pb[o1 + 2]! - sb[o1 + 2]! - (pb[o0 + 2]! - sb[o0 + 2]!);
      full[f]![k] = Math.hypot(dx, dz) > 2 * DRAG_STEP ? Math.max(0, hc - hp) : blended[f]![k]!;
    }
  }
  // A step lifts one foot: where the clip has both in the air (a jump) the one lower in the clip
  // keeps the blended height, so the body does not hang above a floor that simulation 2 stands on.
  for (let k = 1; k < frames - 1; k++) {
    if (full[0]![k]! > blended[0]![k]! && full[1]![k]! > blended[1]![k]!) {
      const stance = clipSole[0]![k]! <= clipSole[1]![k]! ? 0 : 1;
      full[stance]![k] = blended[stance]![k]!;
    }
  }
  const lift = new Float64Array(frames);
  let most = 0;
  for (let f = 0; f < 2; f++) {
    const { leg, foot } = FEET[f]!;
    const need = full[f]!;
    if (!need.some((v) => v > 0)) continue;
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

/** A foot down at both ends of the transition that must go farther than this between them takes a step, metres. */
export const STEP_DISTANCE = 0.04;
/** A foot counts as down at an end of the transition while its sole is lower than this, metres. */
export const STEP_DOWN_HEIGHT = 0.04;
/** A step's lift at its highest, metres (above PLANTED_LOW_HEIGHT of quality.ts, so the foot reads as off the ground). */
export const STEP_HEIGHT = 0.1;
/** A foot whose sole rises higher than this between the ends steps already, metres. */
export const STEP_STEPPED_HEIGHT = 0.08;
/** Fewest frames a step takes: a shorter transition leaves its feet to lockFeet. */
export const STEP_MIN_FRAMES = 6;

const _p0 = new Float64Array(7);
const _pK = new Float64Array(7);
const _rot = new Float64Array(4);

/**
 * Steps, in place, each foot of `frames` poses (the final blend's transition, frame 0 simulation
 * 2's and frame frames - 1 the found clip's) that is on the ground at both ends but stands in
 * different places (farther apart than STEP_DISTANCE) and never rises as high as a step in between
 * (STEP_STEPPED_HEIGHT):
 * such a foot can only slide from one place to the other (the blend spreads the root's error over
 * the transition, and the found clip may have been placed away from simulation 2's feet, e.g. out
 * of the attacker), which a viewer reads as skating. Instead the foot stays where it stood at
 * frame 0, lifts (STEP_HEIGHT at its highest), travels while in the air, and stays where it stands
 * at the last frame, by two-bone IK (ik.ts) on its leg: a stagger step. Two such feet step one
 * after the other (the one with farther to go first), each over half the transition. The root and
 * the other joints are untouched, and frames 0 and frames - 1 are not written. Returns the number
 * of feet stepped.
 */
export function stepFeet(def: CharacterDefinition, poses: Float32Array, frames: number): number {
  const K = frames - 1;
  if (K < STEP_MIN_FRAMES + 1) return 0;
  const bodies = new Float32Array(frames * BODY_FRAME_STRIDE);
  computeBodyTransforms(def, poses, frames, bodies);
  const steps: { leg: Leg; foot: number; d: number }[] = [];
  for (const { leg, foot } of FEET) {
    const o0 = foot * BODY_STRIDE, oK = K * BODY_FRAME_STRIDE + foot * BODY_STRIDE;
    if (!(bodyLowestY(def, bodies, 0, foot) < STEP_DOWN_HEIGHT) || !(bodyLowestY(def, bodies, K * BODY_FRAME_STRIDE, foot) < STEP_DOWN_HEIGHT)) continue;
    const d = Math.hypot(bodies[oK]! - bodies[o0]!, bodies[oK + 2]! - bodies[o0 + 2]!);
    if (!(d > STEP_DISTANCE)) continue;
    let high = 0;
    for (let k = 1; k < K; k++) high = Math.max(high, bodyLowestY(def, bodies, k * BODY_FRAME_STRIDE, foot));
    // It steps already if it rises as high as a step (a walk's swing lifts the sole 11-12 cm); a
    // foot the blend drags along the ground and then lifts a few centimetres still slides (a kick's
    // blend dragged one 30 cm in 5 frames, then lifted it 5 cm).
    if (high > STEP_STEPPED_HEIGHT) continue;
    steps.push({ leg, foot, d });
  }
  if (steps.length === 0) return 0;
  steps.sort((a, b) => b.d - a.d);
  const mid = steps.length === 2 ? Math.round(K / 2) : K - 1;
  steps.forEach(({ leg, foot }, i) => {
    const a = i === 0 ? 1 : mid, b = i === 0 ? mid : K - 1;
    if (b - a < STEP_MIN_FRAMES / (steps.length === 2 ? 2 : 1)) return;
    for (let c = 0; c < 7; c++) {
      _p0[c] = bodies[foot * BODY_STRIDE + c]!;
      _pK[c] = bodies[K * BODY_FRAME_STRIDE + foot * BODY_STRIDE + c]!;
    }
    if (_p0[3]! * _pK[3]! + _p0[4]! * _pK[4]! + _p0[5]! * _pK[5]! + _p0[6]! * _pK[6]! < 0) for (let c = 3; c < 7; c++) _pK[c] = -_pK[c]!;
    for (let k = 1; k < K; k++) {
      const u = k <= a ? 0 : k >= b ? 1 : (k - a) / (b - a);
      // Up first, across while in the air, down last.
      const x = Math.min(1, Math.max(0, (u - 0.25) / 0.5)), g = x * x * (3 - 2 * x);
      const lift = k > a && k < b ? STEP_HEIGHT * Math.min(1, 3 * Math.min(u, 1 - u)) : 0;
      for (let c = 0; c < 3; c++) _target[c] = (1 - g) * _p0[c]! + g * _pK[c]!;
      _target[1]! += lift;
      quatSlerp(_p0, 3, _pK, 3, g, _rot, 0);
      twoBoneIk(def, poses, k * POSE_STRIDE, leg, _target, 0, _rot, 0);
    }
  });
  return steps.length;
}
