/**
 * The search's reach target for a hit (burst.ts hitReach): the no-hit motion's reach plus the
 * blow's velocity change beyond what a stance absorbs in place (options.reachStanceSpeed),
 * carried for options.reachCarry seconds, at most options.maxBlowReach long.
 */
import { beforeAll, expect, test } from 'vitest';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import type { MotionLibrary } from '../../src/core/motion/clip.ts';
import { loadShippedLibrary } from '../../src/core/motion/node-library.ts';
import { hitReach, type BurstStart } from '../../src/core/response/burst.ts';
import { DEFAULT_RESPONSE_OPTIONS } from '../../src/core/response/options.ts';
import { placementFor } from '../../src/core/response/placement.ts';

let library: MotionLibrary;
beforeAll(async () => {
  library = await loadShippedLibrary();
});

const mass = HUMANOID.bodies.reduce((m, b) => m + b.mass, 0);

/** A standing recipient: humanoid3d_walk held at its first frame (it goes nowhere without the hit). */
function held(): BurstStart {
  const clip = library.clips.find((c) => c.name === 'humanoid3d_walk')!;
  const previous = { clip, start: 0, speed: 0, placement: placementFor(0, 0, 0, 0, 0, 0) };
  return { recipient: { pose: clip.poses.slice(0, 67), vel: new Float32Array(57) }, previous, previousStart: 0, delay: 0.15, friction: 0.5 } as unknown as BurstStart;
}

test('a blow the stance absorbs carries nothing; beyond it, the rest is carried for reachCarry, along the blow, capped', () => {
  const o = DEFAULT_RESPONSE_OPTIONS;
  const args = held();
  // No hit: a held pose reaches nowhere.
  const none = hitReach(HUMANOID, o, args, [0, 0, 0]);
  expect(Math.hypot(none[0], none[1])).toBeLessThan(1e-9);
  // A velocity change under reachStanceSpeed: still nowhere.
  const soft = hitReach(HUMANOID, o, args, [0.9 * o.reachStanceSpeed * mass, 0, 0]);
  expect(Math.hypot(soft[0], soft[1])).toBeLessThan(1e-9);
  // 1 m/s along -z: (1 - reachStanceSpeed) * reachCarry along -z.
  const hard = hitReach(HUMANOID, o, args, [0, 5, -mass]);
  expect(hard[0]).toBeCloseTo(0, 9);
  expect(hard[1]).toBeCloseTo(-(1 - o.reachStanceSpeed) * o.reachCarry, 6);
  // Without the stance's share, the whole velocity change is carried.
  const all = hitReach(HUMANOID, { ...o, reachStanceSpeed: 0 }, args, [0, 0, -mass]);
  expect(all[1]).toBeCloseTo(-o.reachCarry, 6);
  // A huge blow: at most maxBlowReach.
  const huge = hitReach(HUMANOID, o, args, [10 * mass, 0, 10 * mass]);
  expect(Math.hypot(huge[0], huge[1])).toBeCloseTo(o.maxBlowReach, 6);
  expect(huge[0]).toBeCloseTo(huge[1], 9);
});
