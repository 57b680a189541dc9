/**
 * WorldOptions.contactMass: a foot's ground contact integrated against the whole character's mass
 * through its joints ('articulated') keeps a standing character up at the 1-4 ms steps a game
 * takes, where against the foot's own mass ('foot', the default) the contact softens until the
 * body rocks and topples within 2 s (issue 15, goal 3; bench/game-step.bench.ts measures the cost).
 * Measured from the pelvis height the world reports, frame by frame.
 */
import { afterEach, describe, expect, test } from 'vitest';
import { HUMANOID, HUMANOID_STANDING_ROOT_HEIGHT } from '../../src/core/character/humanoid.ts';
import { POSE_JOINT_ROT, POSE_STRIDE, VEL_STRIDE } from '../../src/core/character/layout.ts';
import type { Physics, World, WorldOptions } from '../../src/core/physics/index.ts';
import { physics } from './load.ts';

let worlds: World[] = [];
afterEach(() => {
  for (const w of worlds) w.free();
  worlds = [];
});

/** HUMANOID standing in its rest pose, every joint holding it, the ankles stiff (as the game-step bench). */
function standing(p: Physics, o: WorldOptions) {
  const w = p.createWorld(o);
  worlds.push(w);
  return { w, ...standIn(w) };
}

/** The same character added to an existing world. */
function standIn(w: World) {
  const c = w.addCharacter(HUMANOID, { kp: 1000, kv: 60 });
  const pose = new Float64Array(POSE_STRIDE);
  for (let j = 0; j <= 15; j++) pose[6 + 4 * j] = 1;
  pose[1] = HUMANOID_STANDING_ROOT_HEIGHT + 0.0005;
  c.setState(pose);
  c.setTargets(pose, POSE_JOINT_ROT);
  c.setGainScales(Array.from({ length: 15 }, (_, j) => (j === 11 || j === 14 ? 200 : 1)));
  return { c, pose };
}

/** The pelvis height at each 1/60 s frame over `seconds`. */
function pelvisHeights(p: Physics, o: WorldOptions & { dt: number }, seconds: number): number[] {
  const { w, c, pose } = standing(p, o);
  const out: number[] = [];
  for (let f = 0; f < seconds * 60; f++) {
    const n = Math.round((f + 1) / 60 / o.dt) - Math.round(f / 60 / o.dt);
    if (!w.step(n).ok) return out;
    c.readState(pose);
    out.push(pose[1]!);
  }
  return out;
}

const drop = (h: number[]) => HUMANOID_STANDING_ROOT_HEIGHT - Math.min(...h);

describe('contactMass', () => {
  test("at 2 and 4 ms steps the character stands on feet integrated against its whole mass, and topples on feet integrated against their own", async () => {
    const p = await physics();
    for (const dt of [0.002, 0.004]) {
      const articulated = pelvisHeights(p, { dt, contactMass: 'articulated' }, 3);
      const foot = pelvisHeights(p, { dt, contactMass: 'foot' }, 3);
      expect(articulated).toHaveLength(180);
      expect(drop(articulated)).toBeLessThan(0.03);
      expect(drop(foot)).toBeGreaterThan(0.3);
    }
  });

  test('at the pipeline\'s 0.5 ms step both stand, within millimetres of each other', async () => {
    const p = await physics();
    const a = pelvisHeights(p, { dt: 0.0005, contactMass: 'articulated' }, 2);
    const f = pelvisHeights(p, { dt: 0.0005 }, 2);
    expect(drop(a)).toBeLessThan(0.01);
    expect(drop(f)).toBeLessThan(0.01);
    expect(Math.max(...a.map((v, i) => Math.abs(v - f[i]!)))).toBeLessThan(0.005);
  });

  test('shoved over at 4 ms steps, it falls to the ground without diverging, feet flying', async () => {
    const p = await physics();
    for (const push of [40, 120]) {
      const { w, c, pose } = standing(p, { dt: 0.004, contactMass: 'articulated' });
      c.applyImpulse(2, [0, 1.2, 0], [push, 0, push / 3]);
      let low = Infinity;
      for (let f = 0; f < 180; f++) {
        expect(w.step(4).ok).toBe(true);
        c.readState(pose);
        low = Math.min(low, pose[1]!);
      }
      expect(pose.every(Number.isFinite)).toBe(true);
      expect(low).toBeLessThan(0.4);
    }
  });

  test('a snapshot carries the articulated masses: a world restored mid-run goes on bit for bit as the one it was taken from', async () => {
    const p = await physics();
    const o = { dt: 0.002, contactMass: 'articulated' as const };
    const a = standing(p, o), b = standing(p, o);
    // A shove, so the feet work.
    a.c.applyImpulse(0, [0, 0.9, 0], [8, 0, 3]);
    a.w.step(100);
    b.w.restore(a.w.snapshot());
    a.w.step(300);
    b.w.step(300);
    const sa = new Float64Array(POSE_STRIDE + VEL_STRIDE), sb = new Float64Array(POSE_STRIDE + VEL_STRIDE);
    a.c.readState(sa.subarray(0, POSE_STRIDE), sa.subarray(POSE_STRIDE));
    b.c.readState(sb.subarray(0, POSE_STRIDE), sb.subarray(POSE_STRIDE));
    expect(Buffer.from(sb.buffer).equals(Buffer.from(sa.buffer))).toBe(true);
    expect(sa[0]).not.toBe(0);
  });

  test("a character's run does not depend on what its world ran before it (the masses' refresh is the character's own)", async () => {
    const p = await physics();
    const o = { dt: 0.0005, contactMass: 'articulated' as const };
    const run = (w: World) => {
      const { c } = standIn(w);
      c.applyImpulse(0, [0, 0.9, 0], [8, 0, 3]);
      w.step(203);
      const out = new Float64Array(POSE_STRIDE);
      c.readState(out);
      c.free();
      return out;
    };
    const fresh = p.createWorld(o);
    worlds.push(fresh);
    const used = p.createWorld(o);
    worlds.push(used);
    // The used world first runs 7 substeps with another character in it.
    const other = used.addCharacter(HUMANOID, { kp: 1000, kv: 60 });
    other.setState(new Float64Array(POSE_STRIDE).fill(0).map((_, i) => (i === 1 ? 2 : i >= 6 && (i - 6) % 4 === 0 ? 1 : 0)));
    used.step(7);
    other.free();
    const a = run(fresh), b = run(used);
    expect(Buffer.from(b.buffer).equals(Buffer.from(a.buffer))).toBe(true);
  });

  test('a contact mass that is neither is refused by name, and the world keeps its setting', async () => {
    const p = await physics();
    const { w } = standing(p, { dt: 0.002, contactMass: 'articulated' });
    expect(() => w.set({ contactMass: 'whole' as never })).toThrow(/contactMass: expected 'foot' or 'articulated', got whole/);
    expect(w.step(10).ok).toBe(true);
  });
});
