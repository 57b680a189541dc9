/**
 * Several responses in flight on one responder: they compute one at a time, in the order they
 * were asked, each exactly as it would alone; and an AbortSignal rejects its call at once, a call
 * still waiting its turn computing nothing.
 */
import { readFileSync } from 'node:fs';
import { afterAll, beforeAll, expect, it } from 'vitest';
import { POSE_STRIDE, VEL_STRIDE } from '../../src/core/character/layout.ts';
import type { MotionLibrary } from '../../src/core/motion/clip.ts';
import { loadShippedLibrary } from '../../src/core/motion/node-library.ts';
import { samplePose, samplePoseVelocity } from '../../src/core/motion/sample.ts';
import { createLocalResponder } from '../../src/core/response/local.ts';
import type { Responder } from '../../src/core/response/responder.ts';
import type { ImpulseScenario, ResponseResult } from '../../src/core/response/types.ts';
import { WASM_PATH } from './load.ts';

const KICK = { attackerClip: 'humanoid3d_kick', recipientClip: 'humanoid3d_walk', recipientHold: true, facingDeg: 45 };
const PUNCH = { attackerClip: 'humanoid3d_punch', recipientClip: 'humanoid3d_walk', recipientHold: true, facingDeg: 160 };

let library: MotionLibrary;
let responder: Responder;
let push: ImpulseScenario;

beforeAll(async () => {
  library = await loadShippedLibrary();
  responder = createLocalResponder({ library, physicsSource: readFileSync(WASM_PATH) });
  const walk = library.clips.find((c) => c.name === 'humanoid3d_walk')!;
  const pose = new Float32Array(POSE_STRIDE), velocity = new Float32Array(VEL_STRIDE);
  samplePose(walk, 0.6, pose);
  samplePoseVelocity(walk, 0.6, velocity);
  push = { pose, velocity, recipientClip: 'humanoid3d_walk', recipientTime: 0.6, body: 1, point: [pose[0]!, 1.0, pose[2]!], impulse: [40, 0, 0] };
});

afterAll(() => responder?.free());

const same = (a: ResponseResult, b: ResponseResult) => a.frameCount === b.frameCount && Buffer.from(a.recipient.poses.buffer).equals(Buffer.from(b.recipient.poses.buffer));

it('three calls in flight settle in order, each as it computes alone', async () => {
  const order: string[] = [];
  const track = <T>(name: string, p: Promise<T>) => p.then((v) => (order.push(name), v));
  const [a, b, c] = await Promise.all([track('kick', responder.respond(KICK)), track('push', responder.respondToImpulse(push)), track('punch', responder.respond(PUNCH))]);
  expect(order).toEqual(['kick', 'push', 'punch']);
  expect(same(a, await responder.respond(KICK))).toBe(true);
  expect(same(b, await responder.respondToImpulse(push))).toBe(true);
  expect(same(c, await responder.respond(PUNCH))).toBe(true);
});

it('an AbortSignal rejects its call at once, before the call ahead of it is done; the others go on', async () => {
  const order: string[] = [];
  const first = responder.respond(KICK).then((r) => (order.push('first'), r));
  const ac = new AbortController();
  const aborted = responder.respond(PUNCH, { signal: ac.signal }).then(
    () => order.push('aborted resolved'),
    (e: unknown) => order.push(`aborted: ${(e as Error).name}`),
  );
  ac.abort();
  const after = responder.respondToImpulse(push).then((r) => (order.push('after'), r));
  await Promise.all([first, aborted, after]);
  expect(order).toEqual(['aborted: AbortError', 'first', 'after']);
  // An already aborted signal: rejected without queueing.
  await expect(responder.respond(KICK, { signal: AbortSignal.abort() })).rejects.toMatchObject({ name: 'AbortError' });
  // The responder serves the next call as ever. (In-process, a computation holds the thread to its
  // end, so no timer can abort it halfway; with workers an abort there rejects at once.)
  expect((await responder.respond(KICK)).contact).toBe(true);
});
