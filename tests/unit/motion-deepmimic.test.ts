import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import { BODY_FRAME_STRIDE, POSE_STRIDE } from '../../src/core/character/layout.ts';
import { convertDeepMimicFrame, deepMimicToBurst, parseDeepMimic } from '../../src/core/motion/deepmimic.ts';
import { computeBodyTransforms } from '../../src/core/motion/fk.ts';
import { findClip } from '../../src/core/motion/library-file.ts';
import { loadShippedLibrary } from '../../src/core/motion/node-library.ts';
import { samplePose } from '../../src/core/motion/sample.ts';

interface RefFrame {
  clip: string;
  frame: number;
  time: number;
  raw: number[];
  joints: Record<string, [number, number, number]>;
}
const ref = JSON.parse(readFileSync(new URL('../fixtures/deepmimic-reference.json', import.meta.url), 'utf8')) as {
  frames: RefFrame[];
};

/** pybullet link (joint pivot) -> the Burst body whose origin is the same joint. */
const SHARED: Record<string, number> = {
  root: 0, neck: 3,
  right_shoulder: 4, right_elbow: 5, right_wrist: 6,
  left_shoulder: 7, left_elbow: 8, left_wrist: 9,
  right_hip: 10, right_knee: 11, right_ankle: 12,
  left_hip: 13, left_knee: 14, left_ankle: 15,
};
const TOLERANCE = 0.02; // metres

function worstError(bodies: Float32Array, joints: RefFrame['joints']): { err: number; joint: string } {
  let err = 0, joint = '';
  for (const [name, b] of Object.entries(SHARED)) {
    const p = deepMimicToBurst(joints[name]!);
    const d = Math.hypot(bodies[7 * b]! - p[0], bodies[7 * b + 1]! - p[1], bodies[7 * b + 2]! - p[2]);
    if (d > err) { err = d; joint = name; }
  }
  return { err, joint };
}

describe('DeepMimic import against pybullet\'s own humanoid', () => {
  it('has reference frames of several clips, including the most bent chest', () => {
    expect(ref.frames.length).toBeGreaterThanOrEqual(10);
    expect(new Set(ref.frames.map((f) => f.clip)).size).toBeGreaterThanOrEqual(8);
  });

  it('FK of each converted frame puts every shared joint within 2 cm of pybullet\'s', () => {
    const pose = new Float32Array(POSE_STRIDE);
    const bodies = new Float32Array(BODY_FRAME_STRIDE);
    for (const f of ref.frames) {
      convertDeepMimicFrame(f.raw, pose);
      computeBodyTransforms(HUMANOID, pose, 1, bodies);
      const { err, joint } = worstError(bodies, f.joints);
      expect(err, `${f.clip} frame ${f.frame}: ${joint} off by ${(100 * err).toFixed(2)} cm`).toBeLessThan(TOLERANCE);
      // Only the spine split is approximate: with the chest nearly straight (walking), every joint
      // matches to a millimetre.
      if (f.clip.includes('walk')) expect(err, `${f.clip} frame ${f.frame}`).toBeLessThan(0.001);
    }
  });

  it('the hips, knees and ankles (below the spine split) match to a millimetre', () => {
    const pose = new Float32Array(POSE_STRIDE);
    const bodies = new Float32Array(BODY_FRAME_STRIDE);
    for (const f of ref.frames) {
      convertDeepMimicFrame(f.raw, pose);
      computeBodyTransforms(HUMANOID, pose, 1, bodies);
      for (const name of ['right_hip', 'right_knee', 'right_ankle', 'left_hip', 'left_knee', 'left_ankle']) {
        const b = SHARED[name]!;
        const p = deepMimicToBurst(f.joints[name]!);
        const d = Math.hypot(bodies[7 * b]! - p[0], bodies[7 * b + 1]! - p[1], bodies[7 * b + 2]! - p[2]);
        expect(d, `${f.clip} frame ${f.frame} ${name}`).toBeLessThan(0.001);
      }
    }
  });

  it('the shipped library, sampled at each reference frame\'s time, matches pybullet within 2 cm', async () => {
    const lib = await loadShippedLibrary();
    const pose = new Float32Array(POSE_STRIDE);
    const bodies = new Float32Array(BODY_FRAME_STRIDE);
    for (const f of ref.frames) {
      const clip = findClip(lib, f.clip);
      expect(clip, f.clip).toBeDefined();
      samplePose(clip!, f.time, pose);
      computeBodyTransforms(HUMANOID, pose, 1, bodies);
      const { err, joint } = worstError(bodies, f.joints);
      expect(err, `${f.clip} t=${f.time}: ${joint} off by ${(100 * err).toFixed(2)} cm`).toBeLessThan(TOLERANCE);
    }
  });

  it('would notice a wrong axis convention: unconverted positions are far off', () => {
    const f = ref.frames.find((r) => r.clip === 'humanoid3d_walk')!;
    const pose = new Float32Array(POSE_STRIDE);
    const bodies = new Float32Array(BODY_FRAME_STRIDE);
    convertDeepMimicFrame(f.raw, pose);
    computeBodyTransforms(HUMANOID, pose, 1, bodies);
    const raw = f.joints;
    const b = SHARED.right_hip!;
    const p = raw.right_hip!; // pybullet's frame, not converted
    expect(Math.hypot(bodies[7 * b]! - p[0], bodies[7 * b + 1]! - p[1], bodies[7 * b + 2]! - p[2])).toBeGreaterThan(0.05);
  });
});

describe('parseDeepMimic', () => {
  const frame = (d: number) => [d, 0, 0.9, 0, 1, 0, 0, 0, ...Array.from({ length: 36 }, (_, k) => ([0, 4, 9, 13, 17, 22, 26, 31, 35].includes(k) ? 1 : 0))];

  it('reads fps from the durations and keeps every frame', () => {
    const clip = parseDeepMimic(JSON.stringify({ Loop: 'wrap', Frames: [frame(1 / 30), frame(1 / 30), frame(0)] }), 'x', 'x.txt', 'test');
    expect(clip.fps).toBe(30);
    expect(clip.frameCount).toBe(3);
    expect(clip.bodies.length).toBe(3 * BODY_FRAME_STRIDE);
  });

  it('refuses a frame of the wrong length, naming the frame', () => {
    const bad = JSON.stringify({ Frames: [frame(0.1), frame(0.1).slice(0, 40)] });
    expect(() => parseDeepMimic(bad, 'x', 'bad.txt', 'test')).toThrow('Burst.DeepMimic: bad.txt: frame 1: expected 44 numbers, got 40');
  });
});
