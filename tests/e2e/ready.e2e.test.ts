/**
 * Warm start in a page: Responder.ready() resolves only when both workers are up, the physics
 * module is loaded in one and the search database built in the other, and the warm-up responses
 * leave nothing behind. How fast the first response after it is, against the second, is a figure
 * of the bench (bench/ready.bench.ts), not of a test: the machine is shared.
 */
import { afterAll, beforeAll, expect, test } from 'vitest';
import { openBrowser, type BrowserSession } from './browser.ts';
import { buildLibPage, type LibPage } from './lib-page.ts';
import { WARM_START_SCRIPT } from './warm-start-page.ts';


const MAIN = `${WARM_START_SCRIPT}// A per-call filter in the page: its own search worker, over the clips it allows.
const own = await responder.respond(s, { mirrored: false, clips: (c) => !c.name.startsWith('walker/') });
const ownClips = [own.match.clip, ...own.match.alternatives.map((m) => m.clip)];
const filtered = ownClips.every((n) => !library.clips.find((c) => c.name === n).mirrored && !n.startsWith('walker/'));
// Aborted while it computes (in the workers): the call rejects before the one queued after it is done,
// and that one computes as ever.
const order = [];
const ac = new AbortController();
const p1 = responder.respond(s, { signal: ac.signal }).then(() => order.push('resolved'), (e) => order.push(e.name));
const p2 = responder.respond(s).then((r) => (order.push('next'), r));
setTimeout(() => ac.abort(), 30);
const [, next] = await Promise.all([p1, p2]);
const nextSame = next.recipient.poses.every((v, i) => Object.is(v, a.recipient.poses[i]));
// Frames as they are final, through the workers: the deliveries, concatenated, are the result's
// tracks, bit for bit, and the frames before the impact come before the rest is computed.
const chunks = [];
const streamed = await responder.respond(s, { onFrames: (c) => chunks.push({ ...c, at: performance.now() }) });
const doneAt = performance.now();
let upTo = 0, streamSame = true;
for (const c of chunks) {
  if (c.from !== upTo || c.recipient.length !== c.count * POSE_STRIDE) streamSame = false;
  c.recipient.forEach((v, i) => { if (!Object.is(v, streamed.recipient.poses[c.from * POSE_STRIDE + i])) streamSame = false; });
  c.attacker.forEach((v, i) => { if (!Object.is(v, streamed.attacker.poses[c.from * POSE_STRIDE + i])) streamSame = false; });
  upTo = c.from + c.count;
}
const stream = {
  deliveries: chunks.length, same: streamSame && upTo === streamed.frameCount && chunks.at(-1).last === true,
  lastOnly: chunks.filter((c) => c.last).length === 1 && chunks.at(-1).last, asComputed: streamed.recipient.poses.every((v, i) => Object.is(v, a.recipient.poses[i])),
  firstBefore: chunks[0].at < chunks.at(-1).at && chunks.at(-1).at <= doneAt,
};
responder.free();
// A game's hit with impulseLead, through the workers: the reaction delay's frames first (from
// simulation 2's head, while the search runs), then the rest; together the result, bit for bit,
// and the same as the call without a stream.
const leading = createResponder({ library, options: { impulseLead: 0.15 } });
const walk = library.clips.find((c) => c.name === 'humanoid3d_walk');
const hit = { pose: walk.poses.slice(12 * POSE_STRIDE, 13 * POSE_STRIDE), velocity: new Float32Array(VEL_STRIDE), recipientClip: 'humanoid3d_walk', recipientTime: 0.4, body: 2, point: [0, 1.3, 0.1], impulse: [0, 0, -60] };
const hitChunks = [];
const hitStreamed = await leading.respondToImpulse(hit, { onFrames: (c) => hitChunks.push({ ...c, at: performance.now() }) });
const hitPlain = await leading.respondToImpulse(hit);
leading.free();
let hitUpTo = 0, hitSame = true;
for (const c of hitChunks) {
  if (c.from !== hitUpTo) hitSame = false;
  c.recipient.forEach((v, i) => { if (!Object.is(v, hitStreamed.recipient.poses[c.from * POSE_STRIDE + i])) hitSame = false; });
  hitUpTo = c.from + c.count;
}
const impulse = {
  deliveries: hitChunks.length, firstCount: hitChunks[0].count, same: hitSame && hitUpTo === hitStreamed.frameCount,
  asPlain: hitStreamed.recipient.poses.every((v, i) => Object.is(v, hitPlain.recipient.poses[i])), firstBefore: hitChunks[0].at < hitChunks.at(-1).at,
};
window.__ready = { ok: true, stream, impulse, filtered, order, nextSame, ownClips: ownClips.length, same: a.frameCount === b.frameCount && a.recipient.poses.every((v, i) => Object.is(v, b.recipient.poses[i])) };
`;

let built: LibPage | undefined;
let session: BrowserSession | undefined;

beforeAll(async () => {
  built = await buildLibPage(MAIN, '__ready');
  session = await openBrowser();
}, 170_000);

afterAll(async () => {
  await session?.close();
  await built?.close();
});

test('ready() then two responses give the same frames; a stream of frames (a strike\'s, and a game\'s hit\'s lead), a clip filter and an abort work through the workers', async () => {
  const { page, errors } = session!;
  await page.goto(built!.url, { waitUntil: 'load' });
  await page.waitForFunction(() => (window as unknown as { __ready?: unknown }).__ready !== undefined, undefined, { timeout: 120_000 });
  const got = await page.evaluate(() => (window as unknown as { __ready: Record<string, unknown> }).__ready);
  expect(got.error).toBeUndefined();
  expect(got.ok).toBe(true);
  // The warm-up leaves nothing behind: the two responses are bit-identical.
  expect(got.same).toBe(true);
  expect(got.filtered).toBe(true);
  expect(got.order).toEqual(['AbortError', 'next']);
  expect(got.nextSame).toBe(true);
  expect(got.ownClips as number).toBeGreaterThan(1);
  // onFrames through the workers: two deliveries (the frames before the impact, then the rest),
  // which together are the result's tracks, the same as the call without a stream.
  expect(got.stream).toEqual({ deliveries: 2, same: true, lastOnly: true, asComputed: true, firstBefore: true });
  // A game's hit with impulseLead: the 10 frames of the 0.15 s delay first, then the rest.
  expect(got.impulse).toEqual({ deliveries: 2, firstCount: 10, same: true, asPlain: true, firstBefore: true });
  expect(errors).toEqual([]);
});
