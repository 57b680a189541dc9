import { describe, expect, it } from 'vitest';
import { HUMANOID, HUMANOID_STANDING_ROOT_HEIGHT, TOTAL_MASS } from '../../src/core/character/humanoid.ts';
import { rigidBodies, standingCheck, substepSchedule, subtreeInertia } from '../../bench/game-step-model.ts';

const EPS = 1e-9;

describe('game-step bench model', () => {
  it('schedules a game loop: each frame floor or ceil of frame / dt, summing to the simulated time', () => {
    for (const [dt, total] of [[1 / 240, 720], [0.0005, 6000], [0.00075, 4000], [0.004, 750]] as const) {
      const s = substepSchedule(1 / 60, dt, 180);
      const lo = Math.floor(1 / 60 / dt + 1e-9), hi = Math.ceil(1 / 60 / dt - 1e-9);
      for (const n of s) expect(n === lo || n === hi).toBe(true);
      expect(s.reduce((a, n) => a + n, 0)).toBe(total);
    }
    expect([...substepSchedule(1 / 60, 1 / 240, 5)]).toEqual([4, 4, 4, 4, 4]);
  });

  it('stands only while every sample is finite and within the tolerance', () => {
    expect(standingCheck([1, 1.03, 0.97], 1, 0.03 + EPS)).toEqual({ maxDeviation: expect.closeTo(0.03, 12), firstOutside: -1, stands: true });
    const fell = standingCheck([1, 1.01, 0.9, 0.5], 1, 0.03);
    expect(fell.stands).toBe(false);
    expect(fell.firstOutside).toBe(2);
    expect(fell.maxDeviation).toBeCloseTo(0.5, 12);
    const nan = standingCheck([1, NaN, 1], 1, 0.03);
    expect(nan).toEqual({ maxDeviation: Infinity, firstOutside: 1, stands: false });
  });

  it('builds free bodies with HUMANOID masses and inertias, the soles on the ground in the rest pose', () => {
    const bodies = rigidBodies(HUMANOID, HUMANOID_STANDING_ROOT_HEIGHT);
    expect(bodies.reduce((a, b) => a + b.massProperties[1], 0)).toBeCloseTo(TOTAL_MASS, 9);
    bodies.forEach((rb, b) => {
      const def = HUMANOID.bodies[b]!;
      for (let i = 0; i < 3; i++) expect(rb.massProperties[2][i]! * rb.massProperties[1]).toBeCloseTo(def.inertia[i]!, 12);
      expect(rb.massProperties[0]).toEqual(def.com);
      const s = rb.shape;
      if (s.kind === 'capsule' && def.shape.kind === 'capsule') {
        expect(Math.hypot(s.pointB[0] - s.pointA[0], s.pointB[1] - s.pointA[1], s.pointB[2] - s.pointA[2])).toBeCloseTo(2 * def.shape.halfLength, 12);
      } else if (s.kind !== 'box' || def.shape.kind !== 'box') {
        throw new Error(`body ${b}: shape kind changed`);
      }
    });
    for (const foot of [12, 15]) {
      const rb = bodies[foot]!;
      if (rb.shape.kind !== 'box') throw new Error('foot: expected a box');
      expect(rb.restPosition[1] + rb.shape.center[1] - rb.shape.extents[1] / 2).toBeCloseTo(0, 12);
    }
  });

  it('matches the subtree inertia summed from the world rest positions (the slow way)', () => {
    const bodies = rigidBodies(HUMANOID, 0.9);
    const inSubtree = (k: number, b: number): boolean => {
      for (let j = k; j >= 0; j = HUMANOID.bodies[j]!.parent) if (j === b) return true;
      return false;
    };
    for (let b = 1; b < HUMANOID.bodies.length; b++) {
      const want = [0, 0, 0];
      for (let k = 0; k < HUMANOID.bodies.length; k++) {
        if (!inSubtree(k, b)) continue;
        const d = HUMANOID.bodies[k]!;
        const r = [0, 1, 2].map((i) => bodies[k]!.restPosition[i]! + d.com[i]! - bodies[b]!.restPosition[i]!);
        const r2 = r[0]! ** 2 + r[1]! ** 2 + r[2]! ** 2;
        for (let i = 0; i < 3; i++) want[i]! += d.inertia[i]! + d.mass * (r2 - r[i]! ** 2);
      }
      const got = subtreeInertia(HUMANOID, b);
      for (let i = 0; i < 3; i++) expect(got[i]).toBeCloseTo(want[i]!, 12);
    }
    // A hip's subtree is the whole leg: more than the thigh about its own pivot.
    expect(subtreeInertia(HUMANOID, 10)[0]).toBeGreaterThan(2 * subtreeInertia(HUMANOID, 11)[0]);
  });
});
