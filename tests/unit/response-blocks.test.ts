import { describe, expect, test } from 'vitest';
import { BODY_FRAME_STRIDE, JOINT_COUNT, POSE_JOINT_ROT, POSE_ROOT_ROT, POSE_STRIDE } from '../../src/core/character/layout.ts';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import { computeBodyTransforms } from '../../src/core/motion/fk.ts';
import { quatFromAxisAngle, quatNormalize } from '../../src/core/motion/quat.ts';
import { blendAttacker, blendTransition, easeInOut, limitRootSpeed, limitRotationSpeed } from '../../src/core/response/blend.ts';
import { headingOf, placementFor, placePose, placePoint } from '../../src/core/response/placement.ts';
import { capsuleProxies, segmentDistanceSq } from '../../src/core/response/proxies.ts';
import { bodyLowestY, poseErrorDeg } from '../../src/core/response/quality.ts';

import { rng } from './search.fixture.ts';

const EPS = 1e-6;

function randomPose(r: () => number, out: Float32Array, o: number): void {
  out[o] = r() * 2 - 1;
  out[o + 1] = 0.9 + r() * 0.1;
  out[o + 2] = r() * 2 - 1;
  for (let q = 0; q <= JOINT_COUNT; q++) {
    const k = o + (q === 0 ? POSE_ROOT_ROT : POSE_JOINT_ROT + 4 * (q - 1));
    for (let c = 0; c < 4; c++) out[k + c] = r() * 2 - 1;
    quatNormalize(out, k);
  }
}

describe('final blend', () => {
  test('starts on simulation 2, ends exactly on the clip, and spreads the horizontal root error linearly', () => {
    const r = rng(7);
    const frames = 11;
    const sim = new Float32Array(frames * POSE_STRIDE);
    const clip = new Float32Array(frames * POSE_STRIDE);
    for (let k = 0; k < frames; k++) {
      randomPose(r, sim, k * POSE_STRIDE);
      randomPose(r, clip, k * POSE_STRIDE);
    }
    const out = new Float32Array(frames * POSE_STRIDE);
    blendTransition(HUMANOID, sim, clip, frames, out);
    expect(poseErrorDeg(out, 0, sim, 0)).toBeLessThan(1e-3);
    const last = (frames - 1) * POSE_STRIDE;
    expect(Array.from(out.subarray(last))).toEqual(Array.from(clip.subarray(last)));
    // Root position: halfway through, half the final error is added to the simulation.
    const mid = 5 * POSE_STRIDE;
    for (const a of [0, 2]) {
      const err = clip[last + a]! - sim[last + a]!;
      expect(out[mid + a]).toBeCloseTo(sim[mid + a]! + 0.5 * err, 5);
    }
  });

  test('holds the simulation for its first `hold` frames, then spreads the blend over the rest, and still ends exactly on the clip', () => {
    const r = rng(11);
    const frames = 13, hold = 4;
    const sim = new Float32Array(frames * POSE_STRIDE);
    const clip = new Float32Array(frames * POSE_STRIDE);
    for (let k = 0; k < frames; k++) {
      randomPose(r, sim, k * POSE_STRIDE);
      randomPose(r, clip, k * POSE_STRIDE);
    }
    const out = new Float32Array(frames * POSE_STRIDE), plain = new Float32Array(frames * POSE_STRIDE);
    blendTransition(HUMANOID, sim, clip, frames, out, hold);
    blendTransition(HUMANOID, sim, clip, frames, plain);
    // Frames 0..hold are the simulation's (rotations and horizontal root; the height is the
    // simulation's too, as the posture is); the unheld blend has already moved by frame 1.
    for (let k = 0; k <= hold; k++) {
      const o = k * POSE_STRIDE;
      expect(poseErrorDeg(out, o, sim, o)).toBeLessThan(1e-3);
      for (const a of [0, 1, 2]) expect(Math.abs(out[o + a]! - sim[o + a]!)).toBeLessThan(1e-5);
    }
    expect(poseErrorDeg(plain, POSE_STRIDE, sim, POSE_STRIDE)).toBeGreaterThan(1);
    // Then the horizontal root error is spread over frames hold..K: halfway, half of it.
    const K = frames - 1, last = K * POSE_STRIDE, mid = ((hold + K) / 2) * POSE_STRIDE;
    for (const a of [0, 2]) expect(out[mid + a]).toBeCloseTo(sim[mid + a]! + 0.5 * (clip[last + a]! - sim[last + a]!), 5);
    expect(Array.from(out.subarray(last))).toEqual(Array.from(clip.subarray(last)));
    // A hold of 0 is the plain blend, bit for bit.
    const zero = new Float32Array(frames * POSE_STRIDE);
    blendTransition(HUMANOID, sim, clip, frames, zero, 0);
    expect(Array.from(zero)).toEqual(Array.from(plain));
  });

  test('follows one arc: no frame-to-frame jump where the simulation and the clip differ by about pi, whatever the signs', () => {
    // A joint that the simulation holds at +100 degrees about x and the clip at -75 degrees: 175
    // degrees apart, with each track's quaternion signs flipping from frame to frame. A per-frame
    // shorter-arc slerp jumps between the two arcs; the blend must turn smoothly, one step a frame.
    const frames = 21;
    const sim = new Float32Array(frames * POSE_STRIDE);
    const clip = new Float32Array(frames * POSE_STRIDE);
    const j = POSE_JOINT_ROT + 4 * 4; // right elbow
    const wobble = (k: number) => 0.15 * Math.sin(k);
    for (let k = 0; k < frames; k++) {
      const o = k * POSE_STRIDE;
      for (const p of [sim, clip]) {
        p[o + 1] = 0.9;
        p[o + POSE_ROOT_ROT + 3] = 1;
        for (let q = 0; q < JOINT_COUNT; q++) p[o + POSE_JOINT_ROT + 4 * q + 3] = 1;
      }
      quatFromAxisAngle(1, 0, 0, (100 * Math.PI) / 180 + wobble(k), sim, o + j);
      quatFromAxisAngle(1, 0, 0, (-75 * Math.PI) / 180 - wobble(k), clip, o + j);
      if (k % 2) for (let c = 0; c < 4; c++) sim[o + j + c] = -sim[o + j + c]!;
      if (k % 3 === 1) for (let c = 0; c < 4; c++) clip[o + j + c] = -clip[o + j + c]!;
    }
    const out = new Float32Array(frames * POSE_STRIDE);
    blendTransition(HUMANOID, sim, clip, frames, out);
    let worst = 0;
    for (let k = 1; k < frames; k++) {
      const a = new Float32Array(POSE_STRIDE), b = new Float32Array(POSE_STRIDE);
      a.set(out.subarray((k - 1) * POSE_STRIDE, k * POSE_STRIDE));
      b.set(out.subarray(k * POSE_STRIDE, (k + 1) * POSE_STRIDE));
      worst = Math.max(worst, poseErrorDeg(a, 0, b, 0));
    }
    // 175 degrees over 20 frames is under 9 degrees a frame, plus the wobble's 0.3 rad a frame at most.
    expect(worst).toBeLessThan(9 + 2 * 0.15 * (180 / Math.PI) + 1);
  });

  test('sets the root height from the blended posture: a body rising from lying to standing neither floats nor sinks', () => {
    // The simulation lies on the ground (pelvis at 0.15 m, turned 90 degrees about x); the clip stands.
    const frames = 11;
    const sim = new Float32Array(frames * POSE_STRIDE);
    const clip = new Float32Array(frames * POSE_STRIDE);
    const stand = new Float32Array(BODY_FRAME_STRIDE);
    for (let k = 0; k < frames; k++) {
      const o = k * POSE_STRIDE;
      for (const p of [sim, clip]) for (let q = 0; q < JOINT_COUNT; q++) p[o + POSE_JOINT_ROT + 4 * q + 3] = 1;
      quatFromAxisAngle(1, 0, 0, -Math.PI / 2, sim, o + POSE_ROOT_ROT);
      sim[o + 1] = 0.15;
      clip[o + POSE_ROOT_ROT + 3] = 1;
      clip[o + 1] = 0;
    }
    // Clip root height so that its feet rest on the ground.
    computeBodyTransforms(HUMANOID, clip, 1, stand);
    let low = Infinity;
    for (let b = 0; b < 16; b++) low = Math.min(low, bodyLowestY(HUMANOID, stand, 0, b));
    for (let k = 0; k < frames; k++) clip[k * POSE_STRIDE + 1] = -low;
    const out = new Float32Array(frames * POSE_STRIDE);
    blendTransition(HUMANOID, sim, clip, frames, out);
    const bodies = new Float32Array(frames * BODY_FRAME_STRIDE);
    computeBodyTransforms(HUMANOID, out, frames, bodies);
    const simBodies = new Float32Array(BODY_FRAME_STRIDE);
    computeBodyTransforms(HUMANOID, sim, 1, simBodies);
    let simLow = Infinity;
    for (let b = 0; b < 16; b++) simLow = Math.min(simLow, bodyLowestY(HUMANOID, simBodies, 0, b));
    for (let k = 0; k < frames; k++) {
      let l = Infinity;
      for (let b = 0; b < 16; b++) l = Math.min(l, bodyLowestY(HUMANOID, bodies, k * BODY_FRAME_STRIDE, b));
      // The lowest point blends from the lying body's to the standing one's with the eased weight (both on the ground, within 1 mm).
      expect(Math.abs(l - (1 - easeInOut(k / (frames - 1))) * simLow), `frame ${k}`).toBeLessThan(1e-3);
    }
  });

  test('leaves simulation 2 and joins the clip without a velocity jump: the root error is spread with an eased weight', () => {
    // Both stand still, the clip 1 m along x: a linear weight would move the root 1/K a frame from the first step to the last.
    const frames = 21, K = frames - 1;
    const sim = new Float32Array(frames * POSE_STRIDE);
    for (let k = 0; k < frames; k++) {
      const o = k * POSE_STRIDE;
      sim[o + 1] = 1;
      sim[o + POSE_ROOT_ROT + 3] = 1;
      for (let q = 0; q < JOINT_COUNT; q++) sim[o + POSE_JOINT_ROT + 4 * q + 3] = 1;
    }
    const clip = sim.slice();
    for (let k = 0; k < frames; k++) clip[k * POSE_STRIDE]! += 1;
    const out = new Float32Array(frames * POSE_STRIDE);
    blendTransition(HUMANOID, sim, clip, frames, out);
    const step = (k: number) => out[(k + 1) * POSE_STRIDE]! - out[k * POSE_STRIDE]!;
    expect(step(0)).toBeLessThan(0.25 / K);
    expect(step(K - 1)).toBeLessThan(0.25 / K);
    expect(step(K / 2)).toBeGreaterThan(1.25 / K);
    expect(out[K * POSE_STRIDE]! - out[0]!).toBeCloseTo(1, 5);
  });

  test('the rotation speed limit leaves no step faster than the limit, and the first and last frames as they were', () => {
    const frames = 13;
    const poses = new Float32Array(frames * POSE_STRIDE);
    const j = POSE_JOINT_ROT + 4 * 3; // right shoulder: flips by 170 degrees between frames 6 and 7
    for (let k = 0; k < frames; k++) {
      const o = k * POSE_STRIDE;
      poses[o + POSE_ROOT_ROT + 3] = 1;
      for (let q = 0; q < JOINT_COUNT; q++) poses[o + POSE_JOINT_ROT + 4 * q + 3] = 1;
      quatFromAxisAngle(0, 0, 1, k <= 6 ? 0.02 * k : (170 * Math.PI) / 180, poses, o + j);
    }
    const first = poses.slice(0, POSE_STRIDE), last = poses.slice((frames - 1) * POSE_STRIDE);
    const max = 0.5;
    expect(limitRotationSpeed(poses, frames, max)).toBeGreaterThan(2.5);
    for (let k = 1; k < frames; k++) {
      const a = poses.slice((k - 1) * POSE_STRIDE, k * POSE_STRIDE), b = poses.slice(k * POSE_STRIDE, (k + 1) * POSE_STRIDE);
      expect(poseErrorDeg(a, 0, b, 0), `step ${k}`).toBeLessThanOrEqual((max * 180) / Math.PI + 1e-3);
    }
    expect(Array.from(poses.subarray(0, POSE_STRIDE))).toEqual(Array.from(first));
    expect(Array.from(poses.subarray((frames - 1) * POSE_STRIDE))).toEqual(Array.from(last));
  });

  test('the root speed limit lets the root move as fast as simulation 2 or the clip moves its own, and no jump is left at the ends', () => {
    // Simulation 2 thrown at 6.5 m/s for 30 frames at 60 fps; the blend adds 20 cm of the clip's placement on top.
    const frames = 31, fps = 60, max = 4.5 / fps;
    const sim = new Float32Array(frames * POSE_STRIDE);
    for (let k = 0; k < frames; k++) {
      sim[k * POSE_STRIDE + 2] = (6.5 * k) / fps;
      sim[k * POSE_STRIDE + 1] = 0.9;
      sim[k * POSE_STRIDE + POSE_ROOT_ROT + 3] = 1;
    }
    const blend = () => {
      const p = sim.slice();
      for (let k = 0; k < frames; k++) p[k * POSE_STRIDE + 2]! += (0.2 * k) / (frames - 1);
      return p;
    };
    const steps = (p: Float32Array) => Array.from({ length: frames - 1 }, (_, k) => Math.abs(p[(k + 1) * POSE_STRIDE + 2]! - p[k * POSE_STRIDE + 2]!));
    // Held to 4.5 m/s whatever the physics does, the root lags and the ends force a jump (the mutation this guards against).
    const held = blend();
    limitRootSpeed(held, frames, max);
    expect(Math.max(...steps(held)) * fps).toBeGreaterThan(20);
    // Allowed simulation 2's own speed and 1.5 m/s of correction, the blend's 0.4 m/s passes: no pop.
    const p = blend();
    const before = p.slice();
    limitRootSpeed(p, frames, max, [sim], 1.5 / fps);
    for (const d of steps(p)) expect(d * fps).toBeLessThanOrEqual(6.9 + 1e-3);
    expect(Array.from(p)).toEqual(Array.from(before));
    expect(Array.from(p.subarray(0, POSE_STRIDE))).toEqual(Array.from(before.subarray(0, POSE_STRIDE)));
    expect(Array.from(p.subarray((frames - 1) * POSE_STRIDE))).toEqual(Array.from(before.subarray((frames - 1) * POSE_STRIDE)));
  });

  test('the attacker follows its simulation, then returns to its clip', () => {
    const r = rng(3);
    const frames = 12;
    const sim = new Float32Array(frames * POSE_STRIDE);
    const clip = new Float32Array(frames * POSE_STRIDE);
    for (let k = 0; k < frames; k++) {
      randomPose(r, sim, k * POSE_STRIDE);
      randomPose(r, clip, k * POSE_STRIDE);
    }
    const out = new Float32Array(frames * POSE_STRIDE);
    blendAttacker(sim, clip, frames, 3, 4, out);
    for (let k = 0; k <= 3; k++) expect(poseErrorDeg(out, k * POSE_STRIDE, sim, k * POSE_STRIDE)).toBeLessThan(1e-9);
    for (let k = 7; k < frames; k++) expect(poseErrorDeg(out, k * POSE_STRIDE, clip, k * POSE_STRIDE)).toBeLessThan(1e-9);
    expect(poseErrorDeg(out, 5 * POSE_STRIDE, sim, 5 * POSE_STRIDE)).toBeGreaterThan(0.1);
  });
});

describe('placement', () => {
  test('placementFor puts a root at the target position and heading', () => {
    const r = rng(11);
    for (let i = 0; i < 50; i++) {
      const pose = new Float32Array(POSE_STRIDE);
      randomPose(r, pose, 0);
      const h = headingOf(pose, POSE_ROOT_ROT);
      const tx = r() * 4 - 2, tz = r() * 4 - 2, th = r() * 6 - 3;
      const pl = placementFor(pose[0]!, pose[2]!, h, tx, tz, th);
      placePose(pl, pose);
      expect(pose[0]).toBeCloseTo(tx, 5);
      expect(pose[2]).toBeCloseTo(tz, 5);
      const d = Math.atan2(Math.sin(headingOf(pose, POSE_ROOT_ROT) - th), Math.cos(headingOf(pose, POSE_ROOT_ROT) - th));
      expect(Math.abs(d)).toBeLessThan(1e-4);
    }
  });

  test('a quarter turn maps +Z to +X, as a rotation about +Y does', () => {
    const [x, z] = placePoint({ yaw: Math.PI / 2, x: 0, z: 0 }, 0, 1);
    expect(x).toBeCloseTo(1, 12);
    expect(z).toBeCloseTo(0, 12);
  });
});

describe('geometry', () => {
  test('segment distance matches a dense sampling of both segments', () => {
    const r = rng(5);
    for (let i = 0; i < 200; i++) {
      const p = Float64Array.from({ length: 6 }, () => r() * 2 - 1);
      const q = Float64Array.from({ length: 6 }, () => r() * 2 - 1);
      if (i % 10 === 0) q.set([p[0]!, p[1]!, p[2]!, p[0]! + 0.5, p[1]!, p[2]!]); // touching, parallel-ish
      let best = Infinity;
      const n = 200;
      for (let a = 0; a <= n; a++) {
        for (let b = 0; b <= n; b++) {
          const s = a / n, t = b / n;
          const dx = p[0]! + s * (p[3]! - p[0]!) - q[0]! - t * (q[3]! - q[0]!);
          const dy = p[1]! + s * (p[4]! - p[1]!) - q[1]! - t * (q[4]! - q[1]!);
          const dz = p[2]! + s * (p[5]! - p[2]!) - q[2]! - t * (q[5]! - q[2]!);
          best = Math.min(best, dx * dx + dy * dy + dz * dz);
        }
      }
      const d = Math.sqrt(segmentDistanceSq(p, 0, q, 0));
      expect(d).toBeLessThanOrEqual(Math.sqrt(best) + EPS);
      expect(d).toBeGreaterThan(Math.sqrt(best) - 0.02);
    }
  });

  test('the lowest point of each body is the minimum over points sampled on its shape', () => {
    const r = rng(9);
    const pose = new Float32Array(POSE_STRIDE);
    randomPose(r, pose, 0);
    const bodies = new Float32Array(BODY_FRAME_STRIDE);
    computeBodyTransforms(HUMANOID, pose, 1, bodies);
    const proxies = capsuleProxies(HUMANOID);
    expect(proxies.length).toBe(7 * 16);
    for (let b = 0; b < 16; b++) {
      const s = HUMANOID.bodies[b]!.shape;
      const t = b * 7;
      const [qx, qy, qz, qw] = [bodies[t + 3]!, bodies[t + 4]!, bodies[t + 5]!, bodies[t + 6]!];
      const yOf = (v: number[]) => {
        // world y of body-frame point v
        const tx = 2 * (qy * v[2]! - qz * v[1]!), tz = 2 * (qx * v[1]! - qy * v[0]!);
        return bodies[t + 1]! + v[1]! + qw * (2 * (qz * v[0]! - qx * v[2]!)) + (qz * tx - qx * tz);
      };
      let low = Infinity;
      if (s.kind === 'box') {
        for (const sx of [-1, 1]) for (const sy of [-1, 1]) for (const sz of [-1, 1])
          low = Math.min(low, yOf([s.center[0] + sx * s.halfExtents[0], s.center[1] + sy * s.halfExtents[1], s.center[2] + sz * s.halfExtents[2]]));
      } else {
        const ax = s.axis === 'x' ? 0 : s.axis === 'y' ? 1 : 2;
        for (const e of [-1, 1]) {
          const c = [...s.center];
          c[ax] += e * s.halfLength;
          low = Math.min(low, yOf(c) - s.radius);
        }
      }
      expect(bodyLowestY(HUMANOID, bodies, 0, b)).toBeCloseTo(low, 5);
    }
  });

  test('pose error is the worst joint angle, in degrees', () => {
    const a = new Float32Array(POSE_STRIDE);
    for (let q = 0; q <= JOINT_COUNT; q++) a[(q === 0 ? POSE_ROOT_ROT : POSE_JOINT_ROT + 4 * (q - 1)) + 3] = 1;
    const b = a.slice();
    quatFromAxisAngle(0, 0, 1, (30 * Math.PI) / 180, b, POSE_JOINT_ROT + 4 * 9);
    quatFromAxisAngle(1, 0, 0, (10 * Math.PI) / 180, b, POSE_JOINT_ROT + 4 * 2);
    expect(poseErrorDeg(a, 0, b, 0)).toBeCloseTo(30, 3);
  });
});
