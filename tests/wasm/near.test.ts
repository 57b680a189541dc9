import { afterAll, afterEach, beforeAll, describe, expect, test } from 'vitest';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import { BODY_COUNT, BODY_FRAME_STRIDE, VEL_STRIDE } from '../../src/core/character/layout.ts';
import type { Physics } from '../../src/core/physics/index.ts';
import type { World } from '../../src/core/physics/world.ts';
import { NEAR_SLACK, NEAR_TICKS, Nearness } from '../../src/core/response/near.ts';
import { jointTargetsOf, runPass, SIM_DT, SUBSTEPS_PER_TICK, TICKS_PER_FRAME, type PassCharacter } from '../../src/core/response/passes.ts';
import { capsuleProxies, deepestOverlap, worldSegments } from '../../src/core/response/proxies.ts';
import { physics } from './load.ts';
import { restPose, standingHeight } from './scene.ts';

let p: Physics;
let world: World | null = null;
const H = () => standingHeight(HUMANOID) + 0.001;

beforeAll(async () => {
  p = await physics();
});
afterEach(() => {
  world?.free();
  world = null;
});
afterAll(() => world?.free());

/** The gap (metres) between the two characters' capsule proxies, as a reference. */
function gap(a: Float64Array, b: Float64Array): number {
  const proxies = capsuleProxies(HUMANOID);
  const sa = new Float64Array(6 * BODY_COUNT), sb = new Float64Array(6 * BODY_COUNT);
  worldSegments(proxies, a, 0, sa);
  worldSegments(proxies, b, 0, sb);
  return -deepestOverlap(proxies, sa, sb).depth;
}

describe('Nearness', () => {
  test('near exactly while the gap is within the slack plus NEAR_TICKS ticks of both characters\' fastest motion', () => {
    world = p.createWorld({ dt: SIM_DT });
    const a = world.addCharacter(HUMANOID), b = world.addCharacter(HUMANOID);
    const near = new Nearness(HUMANOID);
    a.setState(restPose(H(), 0, 0));
    b.setState(restPose(H(), 3, 0));
    // No last tick to measure speeds by: near.
    expect(near.near(a, b)).toBe(true);
    // At rest 3 m apart: far.
    expect(near.near(a, b)).toBe(false);
    // B closing on A by `step` metres a tick: near once the gap is within the reach.
    const ba = new Float64Array(BODY_FRAME_STRIDE), bb = new Float64Array(BODY_FRAME_STRIDE);
    const step = 0.1;
    let sawFar = false, sawNear = false;
    for (let x = 3 - step; x > 0.05; x -= step) {
      b.setState(restPose(H(), x, 0));
      a.readBodies(ba);
      b.readBodies(bb);
      const g = gap(ba, bb);
      const expected = g < NEAR_SLACK + NEAR_TICKS * step - 1e-9;
      if (Math.abs(g - (NEAR_SLACK + NEAR_TICKS * step)) < 1e-6) continue;
      expect(near.near(a, b), `gap ${g.toFixed(3)} m`).toBe(expected);
      if (expected) sawNear = true;
      else sawFar = true;
    }
    expect(sawFar && sawNear).toBe(true);
  });
});

describe('a pass with coarseAfter', () => {
  function spec(attackerX: number, coarseAfter: number | undefined) {
    const character = (x: number): PassCharacter => {
      const q = restPose(H(), x, 0);
      return { pose: Float32Array.from(q), vel: new Float32Array(VEL_STRIDE), kp: 600, kv: 50, targets: jointTargetsOf(Float32Array.from(q), 1), passiveTicks: 0 };
    };
    return { frames: 13, friction: 1, recipient: character(0), attacker: character(attackerX), coarseAfter, coarseSteps: 6 };
  }

  /** A new world (in `world`) that counts the steps asked of it (the sum of World.step's arguments). */
  function countingWorld(): () => number {
    world = p.createWorld({ dt: SIM_DT });
    let substeps = 0;
    const step = world.step.bind(world);
    world.step = (n = 1) => {
      substeps += n;
      return step(n);
    };
    return () => substeps;
  }

  /** Substeps a pass takes; the record's own count must agree. */
  function substepsOf(s: ReturnType<typeof spec>): { substeps: number; time: number } {
    const count = countingWorld();
    const t0 = world!.time;
    const rec = runPass(world!, HUMANOID, s);
    const time = world!.time - t0;
    const substeps = count();
    expect(world!.dt).toBe(SIM_DT);
    // every step here had both characters in the world (the attacker never leaves these passes)
    expect(rec.steps).toEqual({ one: 0, two: substeps });
    world!.free();
    world = null;
    return { substeps, time };
  }

  test('takes coarse ticks while the attacker stands out of reach, fine ones without coarseAfter or with it near', () => {
    const ticks = 12 * TICKS_PER_FRAME;
    const far = substepsOf(spec(3, 0));
    // The first tick has no speeds to judge by (fine); every later one is 3 steps of 1/360 s.
    expect(far.substeps).toBe(SUBSTEPS_PER_TICK + (ticks - 1) * 3);
    expect(far.time).toBeCloseTo(12 / 60, 9);
    expect(substepsOf(spec(3, undefined)).substeps).toBe(ticks * SUBSTEPS_PER_TICK);
    // Side by side, 0.5 m apart: always within reach.
    expect(substepsOf(spec(0.5, 0)).substeps).toBe(ticks * SUBSTEPS_PER_TICK);
  });

  test('counts the steps taken alone once the attacker has left the world', () => {
    const count = countingWorld();
    // the attacker leaves after 4 control ticks
    const rec = runPass(world!, HUMANOID, { ...spec(3, undefined), attacker: { ...spec(3, undefined).attacker, activeTicks: 4 } });
    expect(rec.steps).toEqual({ one: count() - 4 * SUBSTEPS_PER_TICK, two: 4 * SUBSTEPS_PER_TICK });
  });

  test('refuses an odd number of coarse steps a frame', () => {
    world = p.createWorld({ dt: SIM_DT });
    expect(() => runPass(world!, HUMANOID, { ...spec(3, 0), coarseSteps: 5 })).toThrow(/^Burst\.Pass: coarseSteps: expected an even whole number of steps a frame, got 5$/);
  });
});
