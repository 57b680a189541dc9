/**
 * The capsule proxies' overlap test: the sphere and box rejection in deepestOverlap never turns
 * down a pair that the exact test would choose, with or without a floor, checked against the
 * brute force over every pair on random character poses and random segments.
 */
import { describe, expect, test } from 'vitest';
import { BODY_COUNT, BODY_FRAME_STRIDE, JOINT_COUNT, POSE_JOINT_ROT, POSE_ROOT_ROT, POSE_STRIDE } from '../../src/core/character/layout.ts';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import { computeBodyTransforms } from '../../src/core/motion/fk.ts';
import { quatNormalize } from '../../src/core/motion/quat.ts';
import { capsuleProxies, deepestOverlap, segmentDistanceSq, segmentSpheres, worldSegments } from '../../src/core/response/proxies.ts';
import { rng } from './search.fixture.ts';

const proxies = capsuleProxies(HUMANOID);

/** Every pair, in the same order, no rejection. */
function bruteForce(segA: Float64Array, segB: Float64Array, maskB = 0xffff): { depth: number; a: number; b: number } {
  let best = -Infinity, a = -1, b = -1;
  for (let i = 0; i < BODY_COUNT; i++) {
    for (let j = 0; j < BODY_COUNT; j++) {
      if (((maskB >> j) & 1) === 0) continue;
      const d = proxies[7 * i + 6]! + proxies[7 * j + 6]! - Math.sqrt(segmentDistanceSq(segA, 6 * i, segB, 6 * j));
      if (d > best) {
        best = d; a = i; b = j;
      }
    }
  }
  return { depth: best, a, b };
}

/** A random pose of the humanoid with its root at (x, y, z). */
function poseSegments(r: () => number, x: number, y: number, z: number): Float64Array {
  const pose = new Float32Array(POSE_STRIDE);
  pose[0] = x; pose[1] = y; pose[2] = z;
  for (let q = 0; q <= JOINT_COUNT; q++) {
    const k = q === 0 ? POSE_ROOT_ROT : POSE_JOINT_ROT + 4 * (q - 1);
    for (let c = 0; c < 4; c++) pose[k + c] = r() * 2 - 1;
    quatNormalize(pose, k);
  }
  const bodies = new Float32Array(BODY_FRAME_STRIDE);
  computeBodyTransforms(HUMANOID, pose, 1, bodies);
  const seg = new Float64Array(6 * BODY_COUNT);
  worldSegments(proxies, bodies, 0, seg);
  return seg;
}

function randomSegments(r: () => number, scale: number, shift: number): Float64Array {
  return new Float64Array(6 * BODY_COUNT).map(() => r() * scale + shift);
}

describe('capsule proxies', () => {
  test('each bounding sphere holds its whole capsule', () => {
    const r = rng(3);
    const spheres = new Float64Array(4 * BODY_COUNT);
    for (let n = 0; n < 200; n++) {
      const seg = randomSegments(r, 2, -1);
      segmentSpheres(proxies, seg, spheres);
      for (let i = 0; i < BODY_COUNT; i++) {
        // A point on the segment plus the proxy radius in a random direction.
        const u = r(), o = 6 * i;
        let dx = r() - 0.5, dy = r() - 0.5, dz = r() - 0.5;
        const l = Math.hypot(dx, dy, dz) || 1, rad = proxies[7 * i + 6]!;
        dx *= rad / l; dy *= rad / l; dz *= rad / l;
        const px = seg[o]! + u * (seg[o + 3]! - seg[o]!) + dx, py = seg[o + 1]! + u * (seg[o + 4]! - seg[o + 1]!) + dy, pz = seg[o + 2]! + u * (seg[o + 5]! - seg[o + 2]!) + dz;
        const c = 4 * i;
        expect(Math.hypot(px - spheres[c]!, py - spheres[c + 1]!, pz - spheres[c + 2]!)).toBeLessThanOrEqual(spheres[c + 3]! + 1e-12);
      }
    }
  });

  test('the deepest overlap is the brute force, bit for bit, pair included, with and without a floor and a mask', () => {
    const r = rng(11);
    let touching = 0, apart = 0, rejected = 0;
    for (let n = 0; n < 3000; n++) {
      // Two characters 0 to 1.6 m apart (overlapping, touching, clear), or loose segments.
      let segA: Float64Array, segB: Float64Array;
      if (n % 2 === 0) {
        const d = r() * 1.6, h = r() * Math.PI * 2;
        segA = poseSegments(r, 0, 0.9, 0);
        segB = poseSegments(r, d * Math.sin(h), 0.9 + (r() - 0.5) * 0.4, d * Math.cos(h));
      } else {
        const scale = [0.3, 1, 3][n % 3]!;
        segA = randomSegments(r, scale, 0);
        segB = randomSegments(r, scale, r() * 2);
      }
      const mask = n % 7 === 0 ? 0b1111 : 0xffff;
      const exact = bruteForce(segA, segB, mask);
      if (exact.depth > 0) touching++;
      else apart++;
      expect(deepestOverlap(proxies, segA, segB, mask)).toEqual(exact);
      for (const floor of [-0.2, 0, 0.01, exact.depth, exact.depth - 1e-12, 0.05]) {
        const got = deepestOverlap(proxies, segA, segB, mask, floor);
        if (exact.depth > floor) expect(got).toEqual(exact);
        else {
          expect(got.depth).toBeLessThanOrEqual(floor);
          if (got.a < 0) rejected++;
        }
      }
    }
    // The grid covers both sides of the question, and the rejection does happen.
    expect(touching).toBeGreaterThan(300);
    expect(apart).toBeGreaterThan(300);
    expect(rejected).toBeGreaterThan(300);
  });
});
