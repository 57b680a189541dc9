/**
 * respond(scenario, { onFrames }) (stream.ts): a strike's frames before the impact arrive first,
 * before the result, and the deliveries concatenated are the result's tracks bit for bit: plain,
 * placed in the world, with frames before the impact that the ground lift changes (every frame's
 * root height, on these clips), and where the last frames before the impact depend on the blend;
 * the first comes before simulation 1 starts. A game's own hit delivers its reaction delay's frames
 * first with options.impulseLead (simulation 2's own, while the search runs), then the rest, and in
 * one delivery without; an aborted
 * call hears nothing more; a listener that is no function is refused.
 */
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { createResponder, POSE_STRIDE, SEGMENT, type ResponseResult, type Responder, type Scenario } from '../../src/index.ts';
import type { FramesChunk } from '../../src/core/response/stream.ts';
import { GROUND_TENT } from '../../src/core/response/stream.ts';
import { leadPoses } from '../../src/core/response/burst.ts';
import { VEL_STRIDE } from '../../src/core/character/layout.ts';
import { loadShippedLibrary } from '../../src/core/motion/node-library.ts';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import { LocalPhysics, LocalSearch } from '../../src/core/response/local.ts';
import { Responder as ResponderClass, type ResponderServices } from '../../src/core/response/responder.ts';

let responder: Responder;

beforeAll(async () => {
  responder = createResponder({ library: await loadShippedLibrary(), mode: 'in-process' });
});
afterAll(() => responder?.free());

/** The chunks' frames end to end, checked to follow on from each other. */
function concat(chunks: FramesChunk[], key: 'recipient' | 'attacker'): Float32Array {
  let n = 0;
  for (const c of chunks) n += c[key].length;
  const out = new Float32Array(n);
  let at = 0, frame = 0;
  for (const c of chunks) {
    expect(c.from).toBe(frame);
    frame += c.count;
    out.set(c[key], at);
    at += c[key].length;
  }
  return out;
}

/** Bit-for-bit equality of two float arrays, naming the first float that differs. */
function expectSameBits(got: Float32Array, want: Float32Array, what: string): void {
  expect(got.length, `${what}: length`).toBe(want.length);
  const a = new Uint32Array(got.buffer, got.byteOffset, got.length), b = new Uint32Array(want.buffer, want.byteOffset, want.length);
  const i = a.findIndex((v, k) => v !== b[k]);
  expect(i, `${what}: first differing float (frame ${Math.floor(i / POSE_STRIDE)}, offset ${i % POSE_STRIDE}): ${got[i]} vs ${want[i]}`).toBe(-1);
}

async function streamed(scenario: Scenario, place?: { x: number; z: number; yaw: number }) {
  const chunks: { chunk: FramesChunk; settled: boolean }[] = [];
  let settled = false;
  const result = await responder.respond(scenario, { place, onFrames: (chunk) => chunks.push({ chunk, settled }) }).finally(() => (settled = true));
  return { result, chunks };
}

function checkStream(result: ResponseResult, got: { chunk: FramesChunk; settled: boolean }[]): void {
  const chunks = got.map((c) => c.chunk);
  // Two deliveries, both before the Promise settled; the first holds frames before the impact.
  expect(got.map((c) => c.settled)).toEqual([false, false]);
  expect(chunks.map((c) => c.last)).toEqual([false, true]);
  const nBefore = Math.round(result.impactTime * result.fps);
  expect(chunks[0]!.count).toBe(nBefore - GROUND_TENT);
  expect(chunks[0]!.count).toBeGreaterThan(10);
  expect([...chunks[0]!.segment].every((s) => s === SEGMENT.Before)).toBe(true);
  expect(chunks.reduce((n, c) => n + c.count, 0)).toBe(result.frameCount);
  for (const c of chunks) expect(c.fps).toBe(result.fps);
  expectSameBits(concat(chunks, 'recipient'), result.recipient.poses, 'recipient');
  expectSameBits(concat(chunks, 'attacker'), result.attacker.poses, 'attacker');
  const seg = new Uint8Array(result.frameCount);
  let at = 0;
  for (const c of chunks) {
    seg.set(c.segment, at);
    at += c.count;
  }
  expect(seg).toEqual(result.recipient.segment);
}

describe('respond with onFrames', () => {
  it('delivers the frames before the impact first, then the rest; together they are the result, bit for bit', async () => {
    const { result, chunks } = await streamed({ attackerClip: 'humanoid3d_kick', recipientClip: 'humanoid3d_walk', recipientHold: true, facingDeg: 45 });
    expect(result.contact).toBe(true);
    checkStream(result, chunks);
  });

  it('likewise placed in the world, for a crawl whose last 7 frames before the impact the ground lift of the transition raises', async () => {
    const { result, chunks } = await streamed({ attackerClip: 'humanoid3d_punch', recipientClip: 'humanoid3d_crawl', facingDeg: 180 }, { x: 3, z: -2, yaw: 0.7 });
    checkStream(result, chunks);
  });

  it('likewise for a roll, whose frames before the impact are lifted out of the ground', async () => {
    const { result, chunks } = await streamed({ attackerClip: 'humanoid3d_kick', recipientClip: 'humanoid3d_roll', facingDeg: 180 });
    checkStream(result, chunks);
  });

  it('the first delivery comes before simulation 1 starts, the last after the search and simulation 2', async () => {
    // A responder whose physics and search tell when they are called.
    const library = responder.library;
    const physics = await LocalPhysics.load(HUMANOID);
    const search = new LocalSearch(library, HUMANOID);
    const events: string[] = [];
    const services: ResponderServices = {
      physics: { run: (spec) => (events.push('physics'), physics.run(spec)) },
      search: { query: (q, o) => (events.push('search'), search.query(q, o)) },
      searchWindowFrames: search.database.windowFrames,
      searchRate: search.database.rate,
      free: () => physics.free(),
    };
    const own = new ResponderClass({ library }, Promise.resolve(services));
    try {
      await own.respond(
        { attackerClip: 'humanoid3d_kick', recipientClip: 'humanoid3d_walk', recipientHold: true, facingDeg: 90 },
        { onFrames: (c) => events.push(c.last ? 'last frames' : 'first frames') },
      );
    } finally {
      own.free();
    }
    expect(events.slice(0, 4)).toEqual(['first frames', 'physics', 'search', 'physics']);
    expect(events[events.length - 1]).toBe('last frames');
  });

  it("a game's own hit arrives in one delivery by default, the whole response", async () => {
    const walk = responder.library.clips.find((c) => c.name === 'humanoid3d_walk')!;
    const chunks: FramesChunk[] = [];
    const result = await responder.respondToImpulse({
      pose: walk.poses.slice(12 * POSE_STRIDE, 13 * POSE_STRIDE), velocity: new Float32Array(VEL_STRIDE),
      recipientClip: 'humanoid3d_walk', recipientTime: 0.4, body: 2, point: [0, 1.3, 0.1], impulse: [0, 0, -60],
    }, { onFrames: (c) => chunks.push(c) });
    expect(chunks.map((c) => [c.from, c.last])).toEqual([[0, true]]);
    expectSameBits(chunks[0]!.recipient, result.recipient.poses, 'recipient');
    expect(chunks[0]!.attacker.length).toBe(0);
  });

  it("with impulseLead, a game's own hit delivers the reaction delay's frames first, simulation 2's own, while the search runs; then the rest, together the result bit for bit", async () => {
    const library = responder.library;
    const walk = library.clips.find((c) => c.name === 'humanoid3d_walk')!;
    const hit = {
      pose: walk.poses.slice(12 * POSE_STRIDE, 13 * POSE_STRIDE), velocity: new Float32Array(VEL_STRIDE),
      recipientClip: 'humanoid3d_walk', recipientTime: 0.4, body: 2, point: [0, 1.3, 0.1] as [number, number, number], impulse: [0, 0, -60] as [number, number, number],
    };
    // A search that takes a while and tells when it answers: the first frames must come before it does.
    const physics = await LocalPhysics.load(HUMANOID);
    const search = new LocalSearch(library, HUMANOID);
    const events: string[] = [];
    const services: ResponderServices = {
      physics: { run: (spec, from) => physics.run(spec, from), head: (spec, ticks) => physics.head(spec, ticks) },
      search: {
        query: async (q, o) => {
          const r = await search.query(q, o);
          await new Promise((done) => setTimeout(done, 30));
          events.push('search answers');
          return r;
        },
      },
      searchWindowFrames: search.database.windowFrames,
      searchRate: search.database.rate,
      free: () => physics.free(),
    };
    const options = { impulseLead: 0.15 };
    const own = new ResponderClass({ library, options }, Promise.resolve(services));
    const chunks: FramesChunk[] = [];
    let result: ResponseResult;
    try {
      result = await own.respondToImpulse(hit, { onFrames: (c) => (chunks.push(c), events.push(c.last ? 'last frames' : 'first frames')) });
    } finally {
      own.free();
    }
    expect(events[0]).toBe('first frames');
    expect(events[events.length - 1]).toBe('last frames');
    expect(chunks.map((c) => c.last)).toEqual([false, true]);
    // The reaction delay's frames (0.15 s: frames 0 to 9) are simulation 2's, bit for bit (its
    // joints turned no faster than the blend's limit).
    expect(chunks[0]!.count).toBe(10);
    expect([...chunks[0]!.segment].every((v) => v === SEGMENT.Transition)).toBe(true);
    const plain = createResponder({ library, mode: 'in-process', options });
    const r = await plain.respondToImpulse(hit, { simulations: true }).finally(() => plain.free());
    expectSameBits(chunks[0]!.recipient, leadPoses(r.simulations!.sim2.poses, 9), 'the first frames against simulation 2');
    expect(chunks.reduce((n, c) => n + c.count, 0)).toBe(result.frameCount);
    expectSameBits(concat(chunks, 'recipient'), result.recipient.poses, 'recipient');
    expectSameBits(result.recipient.poses, r.recipient.poses, 'streamed against not');
    expect(chunks[1]!.attacker.length).toBe(0);
  });

  it('an aborted call delivers nothing after its abort; a listener that is no function is refused', async () => {
    const ac = new AbortController();
    const chunks: FramesChunk[] = [];
    const p = responder.respond(
      { attackerClip: 'humanoid3d_spinkick', recipientClip: 'humanoid3d_walk', recipientHold: true, facingDeg: 90 },
      { signal: ac.signal, onFrames: (c) => { chunks.push(c); ac.abort(new Error('stop')); } },
    );
    await expect(p).rejects.toThrow('stop');
    // Let the computation finish unseen: the next call waits for it.
    await responder.respond({ attackerClip: 'humanoid3d_kick', recipientClip: 'humanoid3d_walk', recipientHold: true, facingDeg: 0 });
    expect(chunks.length).toBe(1);
    expect(chunks[0]!.last).toBe(false);

    await expect(responder.respond({ attackerClip: 'humanoid3d_kick', recipientClip: 'humanoid3d_walk', facingDeg: 0 }, { onFrames: 3 as never }))
      .rejects.toThrow(/^Burst\.Respond: onFrames: expected a function/);
  });
});
