/**
 * INTERIM, until the library's createResponder (src/index.ts, physics and search in two workers)
 * lands: the in-process responder (core/response/local.ts, the same pipeline, physics and search)
 * run whole in one worker, so the page can show real responses without blocking its main thread.
 *
 * In:  { id, type: 'library', library } | { id, type: 'respond', scenario }
 * Out: { id, ok: true, result? } | { id, ok: false, message }
 */
import type { MotionLibrary } from '../core/motion/clip.ts';
import { createLocalResponder } from '../core/response/local.ts';
import type { Responder } from '../core/response/responder.ts';
import type { ResponseResult, Scenario } from '../core/response/types.ts';

export type InterimRequest =
  | { id: number; type: 'library'; library: MotionLibrary }
  | { id: number; type: 'respond'; scenario: Scenario }
  /** Test hook: fail on purpose (an uncaught error), to exercise the page's recovery. */
  | { id: number; type: 'crash' };
export type InterimReply = { id: number; ok: true; result?: ResponseResult } | { id: number; ok: false; message: string };

// Written inline so that the bundler ships the module next to this worker.
const WASM_URL = new URL('../../wasm/dist/burst_physics.wasm', import.meta.url);
let responder: Responder | null = null;

addEventListener('message', (e: MessageEvent<InterimRequest>) => {
  const m = e.data;
  void (async () => {
    try {
      if (m.type === 'crash') {
        setTimeout(() => {
          throw new Error('Burst.App: crash requested by the page (test hook)');
        });
        return;
      }
      if (m.type === 'library') {
        if (!responder) {
          responder = createLocalResponder({ library: m.library, physicsSource: WASM_URL });
          await responder.ready();
        } else {
          await responder.setLibrary(m.library);
        }
        postMessage({ id: m.id, ok: true } satisfies InterimReply);
      } else {
        if (!responder) throw new Error('Burst.App: respond before the library was set');
        const result = await responder.respond(m.scenario);
        const transfer = [result.recipient.poses.buffer, result.attacker.poses.buffer];
        postMessage({ id: m.id, ok: true, result } satisfies InterimReply, { transfer });
      }
    } catch (err) {
      postMessage({ id: m.id, ok: false, message: err instanceof Error ? err.message : String(err) } satisfies InterimReply);
    }
  })();
});
