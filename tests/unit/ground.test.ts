/**
 * The import's ground contact (src/core/motion/ground.ts keepGroundContact, run by retargetBvh):
 * no body below the ground, a body lying down on it, and nothing else changed. On motion made to
 * sink and float here, and on the real falls of ../shared/mocap (skipped, saying why, where absent).
 */
import { existsSync, readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it, test } from 'vitest';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import { BODY_FRAME_STRIDE, POSE_STRIDE } from '../../src/core/character/layout.ts';
import { bvhToClip } from '../../src/core/motion/bvh-retarget.ts';
import { writeBvh } from '../../src/core/motion/bvh-write.ts';
import { computeBodyTransforms } from '../../src/core/motion/fk.ts';
import { frameLowestY, HOVER_FAR, keepGroundContact, ON_FLOOR_HEIGHT } from '../../src/core/motion/ground.ts';
import { findClip } from '../../src/core/motion/library-file.ts';
import { loadShippedLibrary } from '../../src/core/motion/node-library.ts';
import { quatAngleBetween } from '../../src/core/motion/quat.ts';

const SHARED = join(fileURLToPath(new URL('../..', import.meta.url)), '..', 'shared', 'mocap');

/** Lowest body point of every frame, metres. */
function lowest(poses: Float32Array, frames: number): Float64Array {
  const b = new Float64Array(BODY_FRAME_STRIDE);
  const out = new Float64Array(frames);
  for (let k = 0; k < frames; k++) {
    computeBodyTransforms(HUMANOID, poses, 1, b, k * POSE_STRIDE);
    out[k] = frameLowestY(HUMANOID, b, 0);
  }
  return out;
}

/** Fastest root rise or fall and fastest joint turn between frames (m/s, rad/s). */
function speeds(poses: Float32Array, frames: number, fps: number): { vy: number; w: number } {
  let vy = 0, w = 0;
  for (let k = 1; k < frames; k++) {
    vy = Math.max(vy, Math.abs(poses[k * POSE_STRIDE + 1]! - poses[(k - 1) * POSE_STRIDE + 1]!) * fps);
    for (let q = 3; q < POSE_STRIDE; q += 4) w = Math.max(w, quatAngleBetween(poses, k * POSE_STRIDE + q, poses, (k - 1) * POSE_STRIDE + q) * fps);
  }
  return { vy, w };
}

describe('ground contact on motion made to sink and float', async () => {
  const lib = await loadShippedLibrary();

  it('a get-up lowered 12 cm into the floor comes out of it, and one raised 10 cm lies back on it', () => {
    const clip = findClip(lib, 'humanoid3d_getup_faceup')!;
    const n = clip.frameCount;
    const original = lowest(clip.poses, n);
    for (const dy of [-0.12, 0.1]) {
      const poses = clip.poses.slice();
      for (let k = 0; k < n; k++) poses[k * POSE_STRIDE + 1]! += dy;
      keepGroundContact(HUMANOID, poses, n, clip.fps);
      const low = lowest(poses, n);
      for (let k = 0; k < n; k++) {
        expect(low[k]!, `dy ${dy}, frame ${k}`).toBeGreaterThan(-1e-6);
        // Lying at the start (the clip starts face down on the floor): on the ground again, as in the clip.
        if (k < 10) expect(Math.abs(low[k]! - Math.max(0, original[k]!)), `dy ${dy}, frame ${k}`).toBeLessThan(0.01);
      }
    }
  });

  it('leaves a jump in the air, and standing frames clear of the ground, exactly as they were', () => {
    const clip = findClip(lib, 'humanoid3d_jump')!;
    const n = clip.frameCount;
    const poses = clip.poses.slice();
    const low0 = lowest(poses, n);
    keepGroundContact(HUMANOID, poses, n, clip.fps);
    const low = lowest(poses, n);
    let airborne = 0;
    for (let k = 0; k < n; k++) {
      const pelvisOver = clip.poses[k * POSE_STRIDE + 1]! - low0[k]!;
      if (low0[k]! > HOVER_FAR + 0.02 && pelvisOver > ON_FLOOR_HEIGHT) {
        // Standing or in the air, clear of the ground: untouched, to the bit.
        expect(Array.from(poses.subarray(k * POSE_STRIDE, (k + 1) * POSE_STRIDE)), `frame ${k}`).toEqual(Array.from(clip.poses.subarray(k * POSE_STRIDE, (k + 1) * POSE_STRIDE)));
        if (low0[k]! > 0.1) airborne++;
      } else if (low0[k]! < 0) {
        // A captured dip: raised out, and only that.
        expect(low[k]!, `frame ${k}`).toBeCloseTo(0, 5);
      }
      expect(low[k]!, `frame ${k}`).toBeGreaterThan(-1e-6);
    }
    expect(airborne).toBeGreaterThan(5);
  });

  it('an arm reaching into the ground is turned out of it at the shoulder, the rest of the pose kept', () => {
    const clip = findClip(lib, 'humanoid3d_crawl')!;
    const n = clip.frameCount;
    const poses = clip.poses.slice();
    // The arms longer in the floor: sink the whole body 6 cm and see the hands come out by the shoulders.
    for (let k = 0; k < n; k++) poses[k * POSE_STRIDE + 1]! -= 0.06;
    const report = keepGroundContact(HUMANOID, poses, n, clip.fps);
    expect(report.deepest).toBeLessThan(1e-6);
    const low = lowest(poses, n);
    for (let k = 0; k < n; k++) expect(low[k]!, `frame ${k}`).toBeGreaterThan(-1e-6);
    // Only the root's height and the shoulders may change.
    const shoulders = new Set([7 + 4 * 3, 7 + 4 * 6]);
    for (let k = 0; k < n; k++) {
      for (let c = 0; c < POSE_STRIDE; c++) {
        if (c === 1 || (c >= 7 && shoulders.has(7 + 4 * Math.floor((c - 7) / 4)))) continue;
        expect(poses[k * POSE_STRIDE + c], `frame ${k} float ${c}`).toBe(clip.poses[k * POSE_STRIDE + c]! - (c === 1 ? 0.06 : 0));
      }
    }
  });

  it('is on by default for BVH, and "as-is" turns it off', () => {
    const clip = findClip(lib, 'humanoid3d_getup_faceup')!;
    const sunk = clip.poses.slice();
    for (let k = 0; k < clip.frameCount; k++) sunk[k * POSE_STRIDE + 1]! -= 0.1;
    const text = writeBvh({ ...clip, poses: sunk });
    const on = bvhToClip(text, 'sunk.bvh', { map: 'burst' });
    const off = bvhToClip(text, 'sunk.bvh', { map: 'burst', ground: 'as-is' });
    expect(Math.min(...lowest(on.poses, on.frameCount))).toBeGreaterThan(-1e-4);
    expect(Math.min(...lowest(off.poses, off.frameCount))).toBeLessThan(-0.08);
    expect(() => bvhToClip(text, 'sunk.bvh', { ground: 'floor' as 'as-is' })).toThrow('Burst.BVH: sunk.bvh: ground must be "contact" or "as-is", got floor');
  });
});

describe('ground contact on the shared falls (../shared/mocap)', () => {
  const files = existsSync(SHARED)
    ? ['cmu', 'reallusion-nc'].flatMap((d) => (existsSync(join(SHARED, d)) ? readdirSync(join(SHARED, d)).filter((f) => f.endsWith('.bvh')).map((f) => join(SHARED, d, f)) : []))
    : [];
  test.skipIf(files.length === 0)('no body below the floor by more than 2 cm, bodies lying on it, no new pops (needs ../shared/mocap; skipped where it is absent)', () => {
    let sankBefore = 0, floatedBefore = 0;
    for (const f of files) {
      const text = readFileSync(f, 'utf8');
      const raw = bvhToClip(text, f, { ground: 'as-is' });
      const clip = bvhToClip(text, f);
      const n = clip.frameCount;
      const low = lowest(clip.poses, n), low0 = lowest(raw.poses, n);
      for (let k = 0; k < n; k++) expect(low[k]!, `${f} frame ${k}`).toBeGreaterThan(-0.02);
      if (Math.min(...low0) < -0.1) sankBefore++;
      // The clip's last half second: the CMU falls end lying on the floor, the others standing.
      // Either way the lowest body is on the ground, not above it.
      let restLow = Infinity, rawRestLow = Infinity;
      for (let k = Math.max(0, n - Math.round(0.5 * clip.fps)); k < n; k++) {
        restLow = Math.min(restLow, low[k]!);
        rawRestLow = Math.min(rawRestLow, low0[k]!);
      }
      expect(restLow, f).toBeLessThan(0.02);
      if (rawRestLow > 0.05) floatedBefore++;
      // The mending adds no pop: root heights and joints turn no faster than 40 rad/s where the raw import does not.
      const s0 = speeds(raw.poses, n, clip.fps), s = speeds(clip.poses, n, clip.fps);
      expect(s.vy, f).toBeLessThan(Math.max(5, s0.vy * 1.25));
      expect(s.w, f).toBeLessThan(Math.max(40, s0.w * 1.05));
    }
    // The raw retarget really sank (the Reallusion falls, the CMU get-up) and floated (the CMU falls).
    expect(sankBefore).toBeGreaterThanOrEqual(5);
    expect(floatedBefore).toBeGreaterThanOrEqual(2);
  });
});
