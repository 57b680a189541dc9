/**
 * Checks of stored motion: what every pose and body transform must satisfy before a clip is made,
 * written to a library file or loaded from one. Each check returns the first fault as text that
 * names the frame and the field (`frame 3: joint 7 rotation has norm 1.42 (expected 1)`), or null;
 * the caller prefixes the file and clip.
 *
 * A pose (layout.ts): every value finite, the root within MAX_ROOT_DISTANCE metres of the origin
 * on each axis, every quaternion of unit norm to NORM_TOLERANCE. Body transforms alike, within
 * MAX_BODY_DISTANCE.
 */
import { BODY_COUNT, BODY_FRAME_STRIDE, BODY_STRIDE, POSE_JOINT_ROT, POSE_ROOT_ROT, POSE_STRIDE } from '../character/layout.ts';

/** Largest |root position| (and |body position|) component, metres: 100 km. */
export const MAX_ROOT_DISTANCE = 1e5;
/** Largest |body position| component, metres: the root's bound and room for the body around it. */
export const MAX_BODY_DISTANCE = MAX_ROOT_DISTANCE + 100;
/** Largest accepted | |q| - 1 | of a stored quaternion (float32 rounding is about 1e-7). */
export const NORM_TOLERANCE = 1e-3;

function fieldOfPose(k: number): string {
  if (k < POSE_ROOT_ROT) return 'root position';
  if (k < POSE_JOINT_ROT) return 'root rotation';
  return `joint ${Math.floor((k - POSE_JOINT_ROT) / 4)} rotation`;
}

const badNorm = (a: Float32Array, o: number): number => {
  const n = Math.hypot(a[o]!, a[o + 1]!, a[o + 2]!, a[o + 3]!);
  return Math.abs(n - 1) > NORM_TOLERANCE ? n : -1;
};
const fmt = (v: number) => (Math.abs(v) >= 1e4 || (v !== 0 && Math.abs(v) < 1e-3) ? v.toExponential(3) : String(Number(v.toFixed(4))));

/** The first fault of frameCount poses (POSE_STRIDE floats each), or null. */
export function poseFault(poses: Float32Array, frameCount: number): string | null {
  for (let f = 0; f < frameCount; f++) {
    const p = f * POSE_STRIDE;
    for (let k = 0; k < POSE_STRIDE; k++) {
      const v = poses[p + k]!;
      if (!Number.isFinite(v)) return `frame ${f}: value ${k} is ${v} (${fieldOfPose(k)})`;
    }
    for (let k = 0; k < 3; k++) {
      const v = poses[p + k]!;
      if (Math.abs(v) > MAX_ROOT_DISTANCE) return `frame ${f}: value ${k} is ${fmt(v)} m (root position; at most ${MAX_ROOT_DISTANCE} m from the origin)`;
    }
    for (let q = POSE_ROOT_ROT; q < POSE_STRIDE; q += 4) {
      const n = badNorm(poses, p + q);
      if (n >= 0) return `frame ${f}: ${fieldOfPose(q)} has norm ${fmt(n)} (expected 1)`;
    }
  }
  return null;
}

/** The first fault of frameCount frames of body transforms (BODY_FRAME_STRIDE floats each), or null. */
export function bodyFault(bodies: Float32Array, frameCount: number): string | null {
  for (let f = 0; f < frameCount; f++) {
    for (let b = 0; b < BODY_COUNT; b++) {
      const o = f * BODY_FRAME_STRIDE + b * BODY_STRIDE;
      for (let k = 0; k < BODY_STRIDE; k++) {
        const v = bodies[o + k]!;
        if (!Number.isFinite(v)) return `frame ${f}: body ${b} value ${k} is ${v}`;
        if (k < 3 && Math.abs(v) > MAX_BODY_DISTANCE) return `frame ${f}: body ${b} position is ${fmt(v)} m from the origin (at most ${MAX_BODY_DISTANCE} m)`;
      }
      const n = badNorm(bodies, o + 3);
      if (n >= 0) return `frame ${f}: body ${b} rotation has norm ${fmt(n)} (expected 1)`;
    }
  }
  return null;
}
