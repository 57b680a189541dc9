import { describe, expect, it } from 'vitest';
import { BODY_COUNT, BODY_FRAME_STRIDE, MIRROR_BODY, POSE_STRIDE } from '../../src/core/character/layout.ts';
import type { Clip } from '../../src/core/motion/clip.ts';
import { makeClip, mirrorClip, MIRRORED_SUFFIX } from '../../src/core/motion/clip-ops.ts';
import { findClip } from '../../src/core/motion/library-file.ts';
import { loadShippedLibrary } from '../../src/core/motion/node-library.ts';

function seeded(seed: number): () => number {
  let s = seed >>> 0;
  return () => ((s = (Math.imul(s, 1664525) + 1013904223) >>> 0) / 4294967296);
}

function randomClip(seed: number, frames: number): Clip {
  const rand = seeded(seed);
  const poses = new Float32Array(frames * POSE_STRIDE);
  for (let f = 0; f < frames; f++) {
    const p = f * POSE_STRIDE;
    poses[p] = 3 * rand() - 1.5; poses[p + 1] = 0.9; poses[p + 2] = 3 * rand() - 1.5;
    for (let q = 3; q < POSE_STRIDE; q += 4) {
      const v = [rand() - 0.5, rand() - 0.5, rand() - 0.5, rand() - 0.5];
      const n = Math.hypot(...v);
      for (let k = 0; k < 4; k++) poses[p + q + k] = v[k]! / n;
    }
  }
  return makeClip('random', 30, poses, { source: 'test' });
}

function mat(q: ArrayLike<number>, o: number): number[] {
  const x = q[o]!, y = q[o + 1]!, z = q[o + 2]!, w = q[o + 3]!;
  return [
    1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
    2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
    2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y),
  ];
}
const mul = (a: number[], b: number[]) => [0, 1, 2].flatMap((i) => [0, 1, 2].map((j) => a[3 * i]! * b[j]! + a[3 * i + 1]! * b[3 + j]! + a[3 * i + 2]! * b[6 + j]!));

describe('mirrorClip', () => {
  it('mirroring twice gives back the original clip', () => {
    const clip = randomClip(3, 12);
    const twice = mirrorClip(mirrorClip(clip));
    expect(twice.name).toBe(clip.name);
    expect(twice.mirrored).toBe(false);
    expect(twice.frameCount).toBe(clip.frameCount);
    for (let k = 0; k < clip.poses.length; k++) expect(Math.abs(twice.poses[k]! - clip.poses[k]!)).toBeLessThan(1e-5);
    for (let k = 0; k < clip.bodies.length; k++) expect(Math.abs(twice.bodies[k]! - clip.bodies[k]!)).toBeLessThan(1e-5);
  });

  it('reflects every body, swapped left for right, across the first frame\'s sagittal plane', () => {
    const clip = randomClip(11, 6);
    const m = mirrorClip(clip);
    expect(m.name).toBe('random' + MIRRORED_SUFFIX);
    expect(m.mirrored).toBe(true);
    // The plane: through the first root position, containing the root's projected +Z axis.
    const R0 = mat(clip.poses, 3);
    const fx = R0[2]!, fz = R0[8]!;
    const fl = Math.hypot(fx, fz);
    const n = [fz / fl, 0, -fx / fl];
    const o = [clip.poses[0]!, 0, clip.poses[2]!];
    const M = [0, 1, 2].flatMap((i) => [0, 1, 2].map((j) => (i === j ? 1 : 0) - 2 * n[i]! * n[j]!));
    const Mx = [-1, 0, 0, 0, 1, 0, 0, 0, 1];
    for (let f = 0; f < clip.frameCount; f++) {
      for (let b = 0; b < BODY_COUNT; b++) {
        const s = f * BODY_FRAME_STRIDE + 7 * b;
        const t = f * BODY_FRAME_STRIDE + 7 * MIRROR_BODY[b]!;
        const p = [0, 1, 2].map((k) => clip.bodies[s + k]! - o[k]!);
        const d = n[0]! * p[0]! + n[2]! * p[2]!;
        for (let k = 0; k < 3; k++) expect(Math.abs(m.bodies[t + k]! - (o[k]! + p[k]! - 2 * d * n[k]!))).toBeLessThan(1e-5);
        const want = mul(mul(M, mat(clip.bodies, s + 3)), Mx);
        const got = mat(m.bodies, t + 3);
        for (let k = 0; k < 9; k++) expect(Math.abs(got[k]! - want[k]!)).toBeLessThan(1e-5);
      }
    }
    // It is a real change: the right hand of the original is not where the mirrored right hand is.
    expect(Math.abs(m.bodies[7 * 6]! - clip.bodies[7 * 6]!) + Math.abs(m.bodies[7 * 6 + 2]! - clip.bodies[7 * 6 + 2]!)).toBeGreaterThan(1e-3);
  });

  it('ships every DeepMimic clip with its mirror, and the mirror of the mirror is the clip', async () => {
    const lib = await loadShippedLibrary();
    expect(lib.clips.length).toBe(40);
    for (const c of lib.clips.filter((x) => !x.mirrored)) {
      const mirrored = findClip(lib, c.name + MIRRORED_SUFFIX);
      expect(mirrored, c.name).toBeDefined();
      expect(mirrored!.mirrored).toBe(true);
      expect(mirrored!.fps).toBe(c.fps);
      const back = mirrorClip(mirrored!);
      let worst = 0;
      for (let k = 0; k < c.poses.length; k++) worst = Math.max(worst, Math.abs(back.poses[k]! - c.poses[k]!));
      expect(worst, c.name).toBeLessThan(1e-5);
    }
  });
});
