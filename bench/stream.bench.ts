/**
 * Streaming (respond(scenario, { onFrames }), stream.ts): the time from the call to the first
 * frame, against the time to the whole result, and whether a game that starts playing at 1x the
 * moment the first frame arrives ever waits for one (a stall): frame k is due k / fps after that
 * first delivery, and a stall is a delivery that comes after its first frame is due (its size, ms).
 * Strikes kick, punch and spinkick at 4 facings against a standing and a walking recipient (24
 * responses), in one Node process: in-process, and in the page's arrangement (bench/threads.ts: the
 * pipeline on the calling thread, the physics and the search in a worker thread each). Then a
 * game's hits (respondToImpulse, 24 of the impulses bench's grid) in the page's arrangement, by
 * default and with options.impulseLead.
 */
import { loadavg } from 'node:os';
import { loadShippedLibrary } from '../src/core/motion/node-library.ts';
import { createResponder, type FramesChunk, type Scenario } from '../src/index.ts';
import { threadsResponder } from './threads.ts';
import { impulseGrid, impulseScenario } from './impulse-audit.ts';

function quantile(xs: number[], q: number): number {
  const s = [...xs].sort((a, b) => a - b);
  const i = (s.length - 1) * q;
  const lo = Math.floor(i), hi = Math.ceil(i);
  return s[lo]! + (s[hi]! - s[lo]!) * (i - lo);
}

const round = (v: number) => Math.round(v * 10) / 10;

interface Tally {
  first: number[];
  whole: number[];
  firstFrames: number[];
  stalls: number[];
  deliveries: number;
  stalled: number;
  n: number;
}

/** One streamed response into the tally: when each delivery came, and the stall against 1x playback from the first. */
async function streamOne(call: (onFrames: (chunk: FramesChunk) => void) => Promise<unknown>, t: Tally): Promise<void> {
  const got: { at: number; chunk: FramesChunk }[] = [];
  const t0 = performance.now();
  await call((chunk) => got.push({ at: performance.now() - t0, chunk }));
  t.whole.push(performance.now() - t0);
  t.n++;
  t.deliveries += got.length;
  t.first.push(got[0]!.at);
  t.firstFrames.push(got[0]!.chunk.count);
  // Playback from the first delivery at 1x: each later delivery against its first frame's due time.
  let stall = 0;
  for (const { at, chunk } of got) stall = Math.max(stall, at - (got[0]!.at + (chunk.from / chunk.fps) * 1000));
  if (stall > 0) {
    t.stalled++;
    t.stalls.push(stall);
  }
}

function summary(t: Tally): object {
  return {
    responses: t.n,
    deliveries: t.deliveries,
    firstFrameMs: { p50: round(quantile(t.first, 0.5)), p95: round(quantile(t.first, 0.95)), max: round(Math.max(...t.first)) },
    wholeResultMs: { p50: round(quantile(t.whole, 0.5)), p95: round(quantile(t.whole, 0.95)), max: round(Math.max(...t.whole)) },
    firstDeliveryFrames: { min: Math.min(...t.firstFrames), p50: quantile(t.firstFrames, 0.5) },
    stalledResponses: t.stalled,
    stallMs: t.stalls.length ? { p50: round(quantile(t.stalls, 0.5)), max: round(Math.max(...t.stalls)) } : null,
  };
}

export default async function streamBench(): Promise<object> {
  const library = await loadShippedLibrary();
  const inProcess = createResponder({ library, mode: 'in-process' });
  const threads = await threadsResponder(library);
  const leading = await threadsResponder(library, { impulseLead: 0.15 });
  try {
    await Promise.all([inProcess.ready(), threads.ready(), leading.ready()]);
    const tally = (): Tally => ({ first: [], whole: [], firstFrames: [], stalls: [], deliveries: 0, stalled: 0, n: 0 });
    const local = tally(), apart = tally();
    for (const attackerClip of ['humanoid3d_kick', 'humanoid3d_punch', 'humanoid3d_spinkick']) {
      for (const recipientHold of [true, false]) {
        for (const facingDeg of [0, 90, 180, 270]) {
          const scenario: Scenario = { attackerClip, recipientClip: 'humanoid3d_walk', recipientHold, facingDeg };
          // The two arrangements in turn, so that the machine's load falls on both alike.
          await streamOne((onFrames) => inProcess.respond(scenario, { onFrames }), local);
          await streamOne((onFrames) => threads.respond(scenario, { onFrames }), apart);
        }
      }
    }
    // A game's hits (bench/impulse-audit.ts: a walker and a runner, 4 directions, 3 sizes) in the
    // page's arrangement, by default (one delivery) and with impulseLead 0.15 s, in turn.
    const hits = tally(), led = tally();
    for (const h of impulseGrid().filter((x) => x.time === 0.3 && x.directionDeg % 90 === 0)) {
      const s = impulseScenario(library, h);
      await streamOne((onFrames) => threads.respondToImpulse(s, { onFrames }), hits);
      await streamOne((onFrames) => leading.respondToImpulse(s, { onFrames }), led);
    }
    return {
      // Other work on the machine lengthens the whole result and so the stalls; the first frame hardly.
      loadAverage: round(loadavg()[0]!),
      ...summary(local),
      // The page's arrangement (bench/threads.ts): the physics and the search in a thread each.
      workers: summary(apart),
      // A game's hits in the workers: the first frame is the whole result's time by default; with
      // impulseLead the delay's frames come first, and a stall is the rest arriving after they ran out.
      gameHits: { workers: summary(hits), impulseLead: summary(led) },
    };
  } finally {
    inProcess.free();
    threads.free();
    leading.free();
  }
}
