/**
 * Streaming (respond(scenario, { onFrames }), stream.ts): the time from the call to the first
 * frame, against the time to the whole result, and whether a game that starts playing at 1x the
 * moment the first frame arrives ever waits for one (a stall): frame k is due k / fps after that
 * first delivery, and a stall is a delivery that comes after its first frame is due (its size, ms).
 * Strikes kick, punch and spinkick at 4 facings against a standing and a walking recipient (24
 * responses), in one Node process, in-process (the page's responder runs the same pipeline on its
 * calling thread, with the physics and search in workers).
 */
import { loadavg } from 'node:os';
import { loadShippedLibrary } from '../src/core/motion/node-library.ts';
import { createResponder, type FramesChunk, type Scenario } from '../src/index.ts';

function quantile(xs: number[], q: number): number {
  const s = [...xs].sort((a, b) => a - b);
  const i = (s.length - 1) * q;
  const lo = Math.floor(i), hi = Math.ceil(i);
  return s[lo]! + (s[hi]! - s[lo]!) * (i - lo);
}

const round = (v: number) => Math.round(v * 10) / 10;

export default async function streamBench(): Promise<object> {
  const responder = createResponder({ library: await loadShippedLibrary(), mode: 'in-process' });
  try {
    await responder.ready();
    const first: number[] = [], whole: number[] = [], firstFrames: number[] = [], stalls: number[] = [];
    let deliveries = 0, stalled = 0, n = 0;
    for (const attackerClip of ['humanoid3d_kick', 'humanoid3d_punch', 'humanoid3d_spinkick']) {
      for (const recipientHold of [true, false]) {
        for (const facingDeg of [0, 90, 180, 270]) {
          const scenario: Scenario = { attackerClip, recipientClip: 'humanoid3d_walk', recipientHold, facingDeg };
          const got: { at: number; chunk: FramesChunk }[] = [];
          const t0 = performance.now();
          await responder.respond(scenario, { onFrames: (chunk) => got.push({ at: performance.now() - t0, chunk }) });
          const tAll = performance.now() - t0;
          n++;
          deliveries += got.length;
          first.push(got[0]!.at);
          whole.push(tAll);
          firstFrames.push(got[0]!.chunk.count);
          // Playback from the first delivery at 1x: each later delivery against its first frame's due time.
          let stall = 0;
          for (const { at, chunk } of got) stall = Math.max(stall, at - (got[0]!.at + (chunk.from / chunk.fps) * 1000));
          if (stall > 0) {
            stalled++;
            stalls.push(stall);
          }
        }
      }
    }
    return {
      // Other work on the machine lengthens the whole result and so the stalls; the first frame hardly.
      loadAverage: round(loadavg()[0]!),
      responses: n,
      deliveries,
      firstFrameMs: { p50: round(quantile(first, 0.5)), p95: round(quantile(first, 0.95)), max: round(Math.max(...first)) },
      wholeResultMs: { p50: round(quantile(whole, 0.5)), p95: round(quantile(whole, 0.95)), max: round(Math.max(...whole)) },
      firstDeliveryFrames: { min: Math.min(...firstFrames), p50: quantile(firstFrames, 0.5) },
      stalledResponses: stalled,
      stallMs: stalls.length ? { p50: round(quantile(stalls, 0.5)), max: round(Math.max(...stalls)) } : null,
    };
  } finally {
    responder.free();
  }
}
