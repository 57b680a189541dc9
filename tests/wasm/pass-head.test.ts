import { afterAll, beforeAll, describe, expect, test } from 'vitest';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import { JOINT_COUNT, POSE_STRIDE, VEL_STRIDE } from '../../src/core/character/layout.ts';
import { loadShippedLibrary } from '../../src/core/motion/node-library.ts';
import type { Physics } from '../../src/core/physics/index.ts';
import type { World } from '../../src/core/physics/world.ts';
import { heldTicks } from '../../src/core/response/desired.ts';
import { LocalPhysics, LocalSearch } from '../../src/core/response/local.ts';
import type { HeadRef, PhysicsService } from '../../src/core/response/options.ts';
import { runHead, runPassFrom } from '../../src/core/response/pass-head.ts';
import { CONTROL_RATE, runPass, SIM_DT, type PassCharacter, type PassRecord, type PassSpec } from '../../src/core/response/passes.ts';
import { computeResponse, type ResponseContext } from '../../src/core/response/pipeline.ts';
import type { Scenario } from '../../src/core/response/types.ts';
import { physics } from './load.ts';
import { quatFromAxisAngle } from '../../src/core/motion/quat.ts';
import { restPose, standingHeight } from './scene.ts';

/** Joint targets (4 * JOINT_COUNT floats): every joint turned by `scale` times its own angle about its own axis. */
function bend(scale: number): Float32Array {
  const out = new Float32Array(4 * JOINT_COUNT);
  for (let j = 0; j < JOINT_COUNT; j++) {
    const ax = Math.sin(1.3 * j + 0.2), ay = Math.cos(0.7 * j + 1.1), az = Math.sin(0.5 * j + 2.0);
    const n = Math.hypot(ax, ay, az);
    quatFromAxisAngle(ax / n, ay / n, az / n, scale * (0.25 + (0.35 * ((j * 7) % 5)) / 4), out, 4 * j);
  }
  return out;
}

let p: Physics;
let world: World;
const H = standingHeight(HUMANOID) + 0.001;

beforeAll(async () => {
  p = await physics();
  world = p.createWorld({ dt: SIM_DT, character: { stiffness: 2e5, damping: 600 } });
});
afterAll(() => world.free());

/** Same bits, every array and number of two records (steps and resumedTicks apart). */
function expectSameRecord(a: PassRecord, b: PassRecord): void {
  const bits = (x: Float32Array) => Buffer.from(x.buffer, x.byteOffset, x.byteLength);
  expect(bits(a.recipientPoses).equals(bits(b.recipientPoses))).toBe(true);
  expect(bits(a.recipientBodies).equals(bits(b.recipientBodies))).toBe(true);
  expect(bits(a.torqueNorm).equals(bits(b.torqueNorm))).toBe(true);
  expect(bits(a.attackerPoses).equals(bits(b.attackerPoses))).toBe(true);
  expect([a.contactEnd, a.touched, ...a.impulse, ...a.blowImpulse, a.diverged]).toEqual([b.contactEnd, b.touched, ...b.impulse, ...b.blowImpulse, b.diverged]);
}

/**
 * A recipient holding a bent pose, then (from tick `change`) another one, and an attacker thrown
 * at it that tracks a moving target with feedforward and leaves 0.05 s after the contact: the
 * fine steps of the contact, the coarse ones after it, and the attacker leaving, in 40 frames.
 */
function spec(change: number, lean: number, friction = 0.9, attackerX = 0.55): PassSpec {
  const ticks = 80;
  const targets = new Float32Array((ticks + 1) * 4 * JOINT_COUNT);
  for (let t = 0; t <= ticks; t++) targets.set(bend(t < change ? 0.2 : lean), t * 4 * JOINT_COUNT);
  const recipient: PassCharacter = { pose: Float32Array.from(restPose(H, 0, 0)), vel: new Float32Array(VEL_STRIDE), kp: 600, kv: 50, targets, passiveTicks: 0 };
  const vel = new Float32Array(VEL_STRIDE);
  vel[0] = attackerX < 1 ? -2.5 : 0;
  const aTargets = new Float32Array((ticks + 1) * 4 * JOINT_COUNT);
  for (let t = 0; t <= ticks; t++) aTargets.set(bend(0.3 + 0.01 * t), t * 4 * JOINT_COUNT);
  const attacker: PassCharacter = {
    pose: Float32Array.from(restPose(H, attackerX, 0)), vel, kp: 800, kv: 60, targets: aTargets, passiveTicks: 0, feedForward: true, leaveAfterContact: 0.05,
  };
  return { frames: 41, friction, recipient, attacker, coarseAfter: 0, coarseSteps: 6, blow: { window: 0.2, bodies: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15] } };
}

describe('a pass resumed from a kept head (pass-head.ts)', () => {
  test('is the whole pass bit for bit, wherever the head stops: before the contact, in it, after the attacker left', () => {
    const whole = runPass(world, HUMANOID, spec(1000, 0.2));
    expect(whole.touched).toBe(true);
    // the contact lasts past tick 19 and the attacker leaves before tick 60 (frame 30)
    expect(whole.contactEnd * CONTROL_RATE).toBeGreaterThan(19);
    expect(whole.attackerPoses.findIndex(Number.isNaN) / POSE_STRIDE).toBeLessThan(30);
    // the attacker left within the pass (NaN poses after), and the pass went coarse
    expect(Number.isNaN(whole.attackerPoses[whole.attackerPoses.length - 1]!)).toBe(true);
    expect(whole.steps.one + whole.steps.two).toBeLessThan(80 * 17);
    for (const ticks of [5, 19, 31, 60]) {
      const head = runHead(world, HUMANOID, spec(1000, 0.2), ticks);
      const rec = runPassFrom(world, HUMANOID, spec(1000, 0.2), head);
      expect(rec.resumedTicks, `head of ${ticks} ticks`).toBe(ticks);
      expectSameRecord(rec, whole);
      expect(head.rec.steps.one + rec.steps.one).toBe(whole.steps.one);
      expect(head.rec.steps.two + rec.steps.two).toBe(whole.steps.two);
    }
  });

  test('... and with the attacker standing apart, where the nearness test takes coarse steps from the start', () => {
    const whole = runPass(world, HUMANOID, spec(1000, 0.2, 0.9, 3));
    expect(whole.touched).toBe(false);
    expect(whole.steps.two).toBeLessThan(80 * 17 / 2);
    for (const ticks of [1, 10, 41]) {
      const head = runHead(world, HUMANOID, spec(1000, 0.2, 0.9, 3), ticks);
      const rec = runPassFrom(world, HUMANOID, spec(1000, 0.2, 0.9, 3), head);
      expect(rec.resumedTicks).toBe(ticks);
      expectSameRecord(rec, whole);
      expect(head.rec.steps.two + rec.steps.two).toBe(whole.steps.two);
    }
  });

  test('one head serves several continuations that differ after it, each its own whole pass', () => {
    const head = runHead(world, HUMANOID, spec(19, 0.2), 19);
    for (const lean of [0.6, -0.4, 0.6]) {
      const rec = runPassFrom(world, HUMANOID, spec(19, lean), head);
      expect(rec.resumedTicks).toBe(19);
      expectSameRecord(rec, runPass(world, HUMANOID, spec(19, lean)));
    }
    // ... and the continuations do differ from each other
    const a = runPassFrom(world, HUMANOID, spec(19, 0.6), head), b = runPassFrom(world, HUMANOID, spec(19, -0.4), head);
    expect(Buffer.from(a.recipientPoses.buffer).equals(Buffer.from(b.recipientPoses.buffer))).toBe(false);
  });

  test('a spec that reads anything else within the head runs whole', () => {
    const head = runHead(world, HUMANOID, spec(1000, 0.2), 19);
    const other = [spec(10, 0.6), spec(1000, 0.2, 0.5), { ...spec(1000, 0.2), coarseSteps: 4 }];
    const kp = spec(1000, 0.2);
    kp.recipient.kp = 601;
    other.push(kp);
    const attackerTarget = spec(1000, 0.2);
    // the attacker's feedforward velocity at tick 18 reads its target at tick 19
    attackerTarget.attacker!.targets[19 * 4 * JOINT_COUNT] += 0.01;
    other.push(attackerTarget);
    for (const s of other) {
      const rec = runPassFrom(world, HUMANOID, s, head);
      expect(rec.resumedTicks).toBe(0);
      expectSameRecord(rec, runPass(world, HUMANOID, s));
    }
  });
});

describe('simulation 2 from its head in the pipeline', () => {
  let local: LocalPhysics;
  let ctx: Omit<ResponseContext, 'physics'>;
  beforeAll(async () => {
    const library = await loadShippedLibrary();
    local = await LocalPhysics.load(HUMANOID);
    const search = new LocalSearch(library, HUMANOID);
    ctx = { character: HUMANOID, library, search, searchWindowFrames: search.database.windowFrames, searchRate: search.database.rate };
  });
  afterAll(() => local.free());

  test.each([
    { attackerClip: 'humanoid3d_kick', recipientClip: 'humanoid3d_walk', recipientHold: true, facingDeg: 0 },
    { attackerClip: 'humanoid3d_punch', recipientClip: 'humanoid3d_walk', recipientHold: false, facingDeg: 90, delay: 0.3 },
  ] as Scenario[])('gives the response of simulation 2 run whole, and resumes the held ticks: %o', async (scenario) => {
    const resumed: number[] = [];
    const withHead: PhysicsService = {
      run: async (s: PassSpec, from?: HeadRef | null) => {
        const r = await local.run(s, from);
        resumed.push(r.resumedTicks);
        return r;
      },
      head: (s: PassSpec, ticks: number) => local.head(s, ticks),
    };
    const a = await computeResponse({ ...ctx, physics: withHead }, scenario);
    const b = await computeResponse({ ...ctx, physics: { run: (s: PassSpec) => local.run(s) } }, scenario);
    expect(resumed.slice(1)).toEqual(resumed.slice(1).map(() => heldTicks(scenario.delay ?? 0.15, CONTROL_RATE)));
    expect(resumed.length).toBeGreaterThan(1);
    expect(Buffer.from(a.recipient.poses.buffer).equals(Buffer.from(b.recipient.poses.buffer))).toBe(true);
    expect(Buffer.from(a.attacker.poses.buffer).equals(Buffer.from(b.attacker.poses.buffer))).toBe(true);
    // the same steps, of which the head's ran beside the search
    const { besideSearch, ...total } = a.timings.physicsSteps;
    expect(total).toEqual({ one: b.timings.physicsSteps.one, two: b.timings.physicsSteps.two });
    expect(besideSearch.two).toBeGreaterThan(0);
    expect(b.timings.physicsSteps.besideSearch).toEqual({ one: 0, two: 0 });
  });
});

test('heldTicks: the ticks i with i / rate <= delay', () => {
  expect(heldTicks(0.15, 120)).toBe(19);
  expect(heldTicks(0, 120)).toBe(1);
  expect(heldTicks(0.1, 120)).toBe(13);
});

