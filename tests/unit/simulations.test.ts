/**
 * respond(scenario, { simulations: true }) (responder.ts, pipeline.ts): the result carries the
 * recipient's poses in the first burst's simulation 1 and simulation 2, each starting at the
 * impact frame of the result's tracks; placed by `place` like the tracks. Without the option the
 * result is the same response, bit for bit, and has no such field.
 */
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { createResponder, POSE_STRIDE, SEGMENT, VEL_STRIDE, type ResponseResult, type Responder, type Scenario } from '../../src/index.ts';
import { POSE_ROOT_POS } from '../../src/core/character/layout.ts';
import { loadShippedLibrary } from '../../src/core/motion/node-library.ts';
import { placePose } from '../../src/core/response/placement.ts';
import { hashBytes } from '../../src/app/hook.ts';

const EPS = 1e-6;
/** The result's track is lifted out of the ground after the passes (assemble.ts keepAboveGround): a few mm at most here. */
const GROUND_LIFT = 0.01;

let responder: Responder;

beforeAll(async () => {
  responder = createResponder({ library: await loadShippedLibrary(), mode: 'in-process' });
});
afterAll(() => responder?.free());

const STANDING: Scenario = { attackerClip: 'humanoid3d_kick', recipientClip: 'humanoid3d_walk', recipientHold: true, facingDeg: 45 };
const WALKING: Scenario = { attackerClip: 'humanoid3d_punch', recipientClip: 'humanoid3d_walk', facingDeg: 0 };

/** Frame 0 of a pass against the result's frame `f`: equal but for the root's height, which the result's ground lift may only raise. */
function expectStartsAt(r: ResponseResult, poses: Float32Array, f: number, what: string): void {
  const o = f * POSE_STRIDE;
  for (let i = 0; i < POSE_STRIDE; i++) {
    const got = poses[i]!, want = r.recipient.poses[o + i]!;
    if (i === POSE_ROOT_POS + 1) {
      expect(want - got, `${what}: root height (result lifted by at most ${GROUND_LIFT} m)`).toBeGreaterThanOrEqual(-EPS);
      expect(want - got, `${what}: root height`).toBeLessThan(GROUND_LIFT);
    } else {
      expect(Math.abs(got - want), `${what}: float ${i} of frame 0 against the result's frame ${f}`).toBeLessThan(EPS);
    }
  }
}

/** Deep equality, numbers to a relative 1e-9 (typed arrays compared by their bytes elsewhere: here element by element). */
function expectClose(got: unknown, want: unknown, where: string): void {
  if (typeof want === 'number' && typeof got === 'number') {
    if (Number.isNaN(want)) expect(Number.isNaN(got), where).toBe(true);
    else expect(Math.abs(got - want), where).toBeLessThanOrEqual(1e-9 * Math.max(1, Math.abs(want)));
    return;
  }
  if (ArrayBuffer.isView(want)) {
    expect(ArrayBuffer.isView(got), where).toBe(true);
    expectClose(Array.from(got as Float32Array), Array.from(want as Float32Array), where);
    return;
  }
  if (typeof want !== 'object' || want === null) {
    expect(got, where).toEqual(want);
    return;
  }
  expect(typeof got, where).toBe('object');
  expect(Object.keys(got as object).sort(), `${where}: keys`).toEqual(Object.keys(want).sort());
  for (const k of Object.keys(want)) expectClose((got as Record<string, unknown>)[k], (want as Record<string, unknown>)[k], `${where}.${k}`);
}

function checkSimulations(r: ResponseResult): void {
  expect(r.contact).toBe(true);
  const s = r.simulations!;
  expect(s).toBeTruthy();
  const impact = Math.round(r.impactTime * r.fps);
  // the transition's frames: from the impact to the hand-over, K + 1 of them
  let transition = 0;
  while (r.recipient.segment[impact + transition] === SEGMENT.Transition) transition++;
  expect(r.recipient.segment[impact - 1]).toBe(SEGMENT.Before);
  expect(transition).toBe(Math.round((r.transition!.end - r.transition!.start) * r.fps) + 1);
  for (const [name, pass] of Object.entries(s)) {
    expect(pass.fromFrame, name).toBe(impact);
    expect(pass.poses.length, name).toBe(pass.frameCount * POSE_STRIDE);
    expect(pass.poses.every(Number.isFinite), `${name}: finite`).toBe(true);
    expectStartsAt(r, pass.poses, impact, name);
  }
  expect(s.sim2.frameCount).toBe(transition);
  // simulation 1 runs on for the search's window, past the hand-over
  expect(s.sim1.frameCount).toBeGreaterThan(s.sim2.frameCount);
  // the two passes part: the naive one and the active one are different motions by the hand-over
  const k = s.sim2.frameCount - 1;
  let apart = 0;
  for (let i = 0; i < POSE_STRIDE; i++) apart = Math.max(apart, Math.abs(s.sim1.poses[k * POSE_STRIDE + i]! - s.sim2.poses[k * POSE_STRIDE + i]!));
  expect(apart).toBeGreaterThan(0.01);
}

describe('respond(scenario, { simulations: true })', () => {
  it('adds both passes from the impact, and changes nothing else', async () => {
    for (const scenario of [STANDING, WALKING]) {
      const plain = await responder.respond(scenario);
      const withSims = await responder.respond(scenario, { simulations: true });
      expect('simulations' in plain).toBe(false);
      checkSimulations(withSims);
      expect(hashBytes(withSims.recipient.poses)).toBe(hashBytes(plain.recipient.poses));
      expect(hashBytes(withSims.attacker.poses)).toBe(hashBytes(plain.attacker.poses));
      expect(hashBytes(withSims.recipient.segment)).toBe(hashBytes(plain.recipient.segment));
      // the figures in doubles: the same to rounding (two calls of the same scenario differ in
      // their last bits with or without the option: the blow's impulse sums, and the float32
      // frames of simulation 1 by an ulp late in its pass)
      const { simulations: _, timings: _t1, ...rest } = withSims;
      const { timings: _t2, ...restPlain } = plain;
      expectClose(rest, restPlain, 'result');
    }
  }, 60_000);

  it('places the passes with the result', async () => {
    const place = { x: 3.5, z: -2, yaw: 1.1 };
    const scene = await responder.respond(STANDING, { simulations: true });
    const placed = await responder.respond(STANDING, { simulations: true, place });
    checkSimulations(placed);
    for (const name of ['sim1', 'sim2'] as const) {
      const want = scene.simulations![name].poses.slice();
      for (let o = 0; o < want.length; o += POSE_STRIDE) placePose(place, want, o);
      const got = placed.simulations![name].poses;
      expect(got.length, name).toBe(want.length);
      let worst = 0;
      for (let i = 0; i < got.length; i++) worst = Math.max(worst, Math.abs(got[i]! - want[i]!));
      expect(worst, `${name}: placed frames against the scene's placed here`).toBeLessThan(1e-5);
    }
  }, 60_000);

  it('is null for a strike that misses, and refuses a value that is no boolean', async () => {
    const miss = await responder.respond({ ...STANDING, distance: 3 }, { simulations: true });
    expect(miss.contact).toBe(false);
    expect(miss.simulations).toBeNull();
    await expect(responder.respond(STANDING, { simulations: 'yes' as unknown as boolean })).rejects.toThrow(/Burst\.Respond: simulations: expected true or false/);
  }, 60_000);
});

describe('respondToImpulse(hit, { simulations: true })', () => {
  it('adds both passes from the hit (frame 0), the first frame the hit\'s own pose, and changes nothing else', async () => {
    const library = await loadShippedLibrary();
    const walk = library.clips.find((c) => c.name === 'humanoid3d_walk')!;
    // the walker half a second in, struck on the chest from the front
    const t = 0.5, f = Math.round(t * walk.fps);
    const pose = walk.poses.slice(f * POSE_STRIDE, (f + 1) * POSE_STRIDE);
    const hit = { pose, velocity: new Float32Array(VEL_STRIDE), recipientClip: 'humanoid3d_walk', recipientTime: t, body: 2, point: [pose[0]!, pose[1]! + 0.3, pose[2]!] as [number, number, number], impulse: [0, 0, -90] as [number, number, number] };
    const plain = await responder.respondToImpulse(hit);
    const withSims = await responder.respondToImpulse(hit, { simulations: true });
    expect('simulations' in plain).toBe(false);
    const s = withSims.simulations!;
    expect(s.sim1.fromFrame).toBe(0);
    expect(s.sim2.fromFrame).toBe(0);
    expect(s.sim2.frameCount).toBe(Math.round(withSims.transition!.end * withSims.fps) + 1);
    expect(s.sim1.frameCount).toBeGreaterThan(s.sim2.frameCount);
    for (const [name, pass] of Object.entries(s)) {
      expect(pass.poses.length, name).toBe(pass.frameCount * POSE_STRIDE);
      expect(pass.poses.every(Number.isFinite), `${name}: finite`).toBe(true);
      expectStartsAt(withSims, pass.poses, 0, name);
    }
    expect(hashBytes(withSims.recipient.poses)).toBe(hashBytes(plain.recipient.poses));
    await expect(responder.respondToImpulse(hit, { simulations: 1 as unknown as boolean })).rejects.toThrow(/Burst\.Respond: simulations: expected true or false/);
  }, 60_000);
});
