/**
 * Sampling clips in time: poses by interpolation, velocities by finite differences. Allocation-free.
 *
 * Frame i of a clip is at time i / fps seconds; a clip lasts (frameCount - 1) / fps seconds. Times
 * outside [0, duration] are clamped to it (clips do not loop here; callers that loop wrap t).
 */
import { JOINT_COUNT, POSE_JOINT_ROT, POSE_ROOT_ROT, POSE_STRIDE, VEL_JOINT, VEL_ROOT_ANG, VEL_ROOT_LIN } from '../character/layout.ts';
import type { Clip } from './clip.ts';
import { quatMulConjA, quatMulConjB, quatSlerp, quatToRotationVector } from './quat.ts';

/** Duration of a clip in seconds: (frameCount - 1) / fps. */
export function clipDuration(clip: Clip): number {
  return (clip.frameCount - 1) / clip.fps;
}

/**
 * out[oo..oo+POSE_STRIDE) = the pose a fraction u of the way from pose a (at ao) to pose b (at bo):
 * root position linearly, every rotation by slerp along the shorter arc. `out` may be a or b.
 */
export function interpolatePoses(
  a: Float32Array | Float64Array,
  ao: number,
  b: Float32Array | Float64Array,
  bo: number,
  u: number,
  out: Float32Array | Float64Array,
  oo: number,
): void {
  const ax = a[ao]!, ay = a[ao + 1]!, az = a[ao + 2]!;
  out[oo] = ax + u * (b[bo]! - ax);
  out[oo + 1] = ay + u * (b[bo + 1]! - ay);
  out[oo + 2] = az + u * (b[bo + 2]! - az);
  for (let q = POSE_ROOT_ROT; q < POSE_STRIDE; q += 4) quatSlerp(a, ao + q, b, bo + q, u, out, oo + q);
}

/**
 * Writes the clip's pose at time t (seconds) into out at oo (POSE_STRIDE floats), interpolating
 * between the two nearest frames.
 */
export function samplePose(clip: Clip, t: number, out: Float32Array | Float64Array, oo = 0): void {
  const last = clip.frameCount - 1;
  let x = t * clip.fps;
  if (!(x > 0)) x = 0; // also catches NaN
  if (x >= last) {
    const src = clip.poses;
    const o = last * POSE_STRIDE;
    for (let k = 0; k < POSE_STRIDE; k++) out[oo + k] = src[o + k]!;
    return;
  }
  const i = Math.floor(x);
  interpolatePoses(clip.poses, i * POSE_STRIDE, clip.poses, (i + 1) * POSE_STRIDE, x - i, out, oo);
}

const _p0 = new Float64Array(POSE_STRIDE);
const _p1 = new Float64Array(POSE_STRIDE);
const _dq = new Float64Array(4);

/**
 * Writes the velocity of the pose between two poses p0 and p1 that are dt seconds apart into out at
 * oo (VEL_STRIDE floats): root linear velocity (world, m/s), root angular velocity (world, rad/s),
 * each joint's angular velocity in the child body's frame relative to the parent (rad/s).
 */
export function poseVelocity(
  p0: Float32Array | Float64Array,
  o0: number,
  p1: Float32Array | Float64Array,
  o1: number,
  dt: number,
  out: Float32Array | Float64Array,
  oo = 0,
): void {
  const inv = 1 / dt;
  for (let k = 0; k < 3; k++) out[oo + VEL_ROOT_LIN + k] = (p1[o1 + k]! - p0[o0 + k]!) * inv;
  // World angular velocity: q1 = exp(w dt) q0, so w dt = log(q1 conj(q0)).
  quatMulConjB(p1, o1 + POSE_ROOT_ROT, p0, o0 + POSE_ROOT_ROT, _dq, 0);
  quatToRotationVector(_dq, 0, out, oo + VEL_ROOT_ANG);
  for (let k = 0; k < 3; k++) out[oo + VEL_ROOT_ANG + k]! *= inv;
  // Child-frame angular velocity: l1 = l0 exp(w dt), so w dt = log(conj(l0) l1).
  for (let j = 0; j < JOINT_COUNT; j++) {
    const q = POSE_JOINT_ROT + 4 * j;
    quatMulConjA(p0, o0 + q, p1, o1 + q, _dq, 0);
    const v = oo + VEL_JOINT + 3 * j;
    quatToRotationVector(_dq, 0, out, v);
    out[v]! *= inv;
    out[v + 1]! *= inv;
    out[v + 2]! *= inv;
  }
}

/**
 * Writes the clip's pose velocity at time t (seconds) into out at oo (VEL_STRIDE floats, layout.ts):
 * a central difference over one frame period (t - dt/2 to t + dt/2, dt = 1 / fps), one-sided at
 * the clip's ends.
 */
export function samplePoseVelocity(clip: Clip, t: number, out: Float32Array | Float64Array, oo = 0): void {
  const dt = 1 / clip.fps;
  const duration = clipDuration(clip);
  let t0 = t - dt / 2;
  let t1 = t + dt / 2;
  if (!(t0 > 0)) {
    t0 = 0;
    t1 = Math.min(dt, duration);
  } else if (t1 > duration) {
    t1 = duration;
    t0 = Math.max(0, duration - dt);
  }
  samplePose(clip, t0, _p0);
  samplePose(clip, t1, _p1);
  poseVelocity(_p0, 0, _p1, 0, t1 - t0 || dt, out, oo);
}
