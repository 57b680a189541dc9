import { describe, expect, it } from 'vitest';
import { POSE_STRIDE, VEL_JOINT, VEL_ROOT_ANG, VEL_ROOT_LIN, VEL_STRIDE } from '../../src/core/character/layout.ts';
import { makeClip, resampleClip } from '../../src/core/motion/clip-ops.ts';
import { quatAngleBetween, quatFromAxisAngle, quatMul } from '../../src/core/motion/quat.ts';
import { clipDuration, samplePose, samplePoseVelocity } from '../../src/core/motion/sample.ts';

const FPS = 30;
const W_ROOT = 2; // rad/s about world Y
const W_WAIST = 1.5; // rad/s about the abdomen's own X
const V = [1, 0, -0.5];
// The waist's rotation at time t is L0 * exp(W_WAIST t X): a fixed tilt, then a spin about the child's X.
const L0 = new Float64Array(4);
quatFromAxisAngle(0, 0, 1, 0.7, L0, 0);

function analyticClip(frames: number) {
  const poses = new Float32Array(frames * POSE_STRIDE);
  const spin = new Float64Array(4);
  for (let f = 0; f < frames; f++) {
    const t = f / FPS, p = f * POSE_STRIDE;
    poses[p] = V[0]! * t; poses[p + 1] = 1 + V[1]! * t; poses[p + 2] = V[2]! * t;
    quatFromAxisAngle(0, 1, 0, W_ROOT * t, poses, p + 3);
    for (let q = 7; q < POSE_STRIDE; q += 4) poses[p + q + 3] = 1;
    quatFromAxisAngle(1, 0, 0, W_WAIST * t, spin, 0);
    quatMul(L0, 0, spin, 0, poses, p + 7);
  }
  return makeClip('analytic', FPS, poses);
}

describe('samplePose', () => {
  const clip = analyticClip(10);
  const out = new Float32Array(POSE_STRIDE);

  it('returns the frames themselves at frame times', () => {
    samplePose(clip, 4 / FPS, out);
    for (let k = 0; k < POSE_STRIDE; k++) expect(out[k]).toBeCloseTo(clip.poses[4 * POSE_STRIDE + k]!, 5);
  });

  it('interpolates halfway: position linearly, rotation by half the angle', () => {
    samplePose(clip, 4.5 / FPS, out);
    expect(out[0]).toBeCloseTo(V[0]! * 4.5 / FPS, 6);
    const want = new Float64Array(4);
    quatFromAxisAngle(0, 1, 0, (W_ROOT * 4.5) / FPS, want, 0);
    expect(quatAngleBetween(out, 3, want, 0)).toBeLessThan(1e-5);
  });

  it('clamps outside the clip', () => {
    samplePose(clip, -1, out);
    expect(out[0]).toBe(clip.poses[0]);
    samplePose(clip, 100, out);
    expect(out[0]).toBe(clip.poses[9 * POSE_STRIDE]);
  });
});

describe('samplePoseVelocity', () => {
  const clip = analyticClip(10);
  const vel = new Float32Array(VEL_STRIDE);

  it('recovers constant linear and angular velocities, joints in the child frame', () => {
    for (const t of [0, 3.3 / FPS, clipDuration(clip)]) {
      samplePoseVelocity(clip, t, vel);
      for (let k = 0; k < 3; k++) expect(vel[VEL_ROOT_LIN + k]).toBeCloseTo(V[k]!, 4);
      expect(vel[VEL_ROOT_ANG]).toBeCloseTo(0, 4);
      expect(vel[VEL_ROOT_ANG + 1]).toBeCloseTo(W_ROOT, 4);
      expect(vel[VEL_ROOT_ANG + 2]).toBeCloseTo(0, 4);
      // In the child frame the waist spins about X; in the parent frame it would be tilted by L0.
      expect(vel[VEL_JOINT]).toBeCloseTo(W_WAIST, 4);
      expect(vel[VEL_JOINT + 1]).toBeCloseTo(0, 4);
      expect(vel[VEL_JOINT + 2]).toBeCloseTo(0, 4);
      for (let k = VEL_JOINT + 3; k < VEL_STRIDE; k++) expect(vel[k]).toBe(0);
    }
  });
});

describe('resampleClip', () => {
  it('keeps the duration and samples the same motion at the new rate', () => {
    const clip = analyticClip(31); // 1 s at 30 fps
    const r = resampleClip(clip, 120);
    expect(r.frameCount).toBe(121);
    expect(clipDuration(r)).toBeCloseTo(clipDuration(clip), 9);
    const a = new Float32Array(POSE_STRIDE);
    samplePose(clip, 37 / 120, a);
    for (let k = 0; k < POSE_STRIDE; k++) expect(r.poses[37 * POSE_STRIDE + k]).toBeCloseTo(a[k]!, 5);
    const want = new Float64Array(4);
    quatFromAxisAngle(0, 1, 0, (W_ROOT * 37) / 120, want, 0);
    expect(quatAngleBetween(r.poses, 37 * POSE_STRIDE + 3, want, 0)).toBeLessThan(1e-5);
  });
});
