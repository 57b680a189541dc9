/**
 * The controller's desired joint rotations over the transition, theta_d(t) (paper section 4): a
 * slerp from the previous motion's posture to the found clip's, with an ease-in/ease-out weight
 * that starts after the reaction delay. Until the delay the controller keeps tracking the
 * previous motion (the paper delays "changing the desired values"), so the struck body keeps the
 * muscle tone of what it was doing and only then turns toward the found clip: a long delay shows
 * as a body that is "stunned", a short one as one that anticipates.
 */
import { JOINT_COUNT, POSE_JOINT_ROT, POSE_STRIDE } from '../character/layout.ts';
import { quatSlerpArc } from '../motion/quat.ts';
import { alignSigns, easeInOut, makeContinuous } from './blend.ts';

export { easeInOut } from './blend.ts';

/**
 * Writes the desired joint rotations (JOINT_COUNT quats, x y z w, 4 * JOINT_COUNT floats a tick)
 * for `ticks` control ticks at `rate` Hz from the impact into `out`. `prev` and `next` hold the
 * previous clip's and the found clip's poses (POSE layout) at the same ticks; the blend weight is
 * 0 until `delay` and rises with easeInOut to 1 at `duration` (the hand-over). Both tracks are
 * made hemisphere-continuous and sign-aligned (blend.ts) on copies, so the slerp follows one arc.
 */
export function desiredRotations(
  prev: Float32Array,
  next: Float32Array,
  ticks: number,
  rate: number,
  delay: number,
  duration: number,
  out: Float32Array,
): void {
  const span = Math.max(1e-6, duration - delay);
  // 0 for exactly the first heldTicks(delay, rate) ticks, whatever the span.
  const weight = (i: number) => easeInOut((i / rate - delay) / span);
  const a = prev.slice(0, ticks * POSE_STRIDE), b = next.slice(0, ticks * POSE_STRIDE);
  makeContinuous(a, ticks);
  makeContinuous(b, ticks);
  alignSigns(a, b, ticks, weight);
  for (let i = 0; i < ticks; i++) {
    const w = weight(i);
    const p = i * POSE_STRIDE + POSE_JOINT_ROT;
    const o = i * 4 * JOINT_COUNT;
    // Weight 0: the previous motion's rotation itself (normalised), not a slerp's zero-weighted sum,
    // whose zero components take their sign from the clip (so a kept head fits any match, pass-head.ts).
    if (w === 0) {
      for (let j = 0; j < JOINT_COUNT; j++) quatSlerpArc(a, p + 4 * j, a, p + 4 * j, 0, out, o + 4 * j);
    } else {
      for (let j = 0; j < JOINT_COUNT; j++) quatSlerpArc(a, p + 4 * j, b, p + 4 * j, w, out, o + 4 * j);
    }
  }
}

/**
 * The control ticks from the impact over which desiredRotations holds the previous motion (its
 * blend weight exactly 0, whatever the hand-over): ticks i with i / rate - delay <= 0. Simulation
 * 2's first that many ticks do not depend on the found clip (pass-head.ts).
 */
export function heldTicks(delay: number, rate: number): number {
  let i = 0;
  while (i / rate - delay <= 0) i++;
  return i;
}
