/**
 * The responder host: runs the library's createResponder (src/index.ts) in a worker of its own,
 * in its 'workers' mode, so the physics and the search still run in two workers (started from
 * here) and even the pipeline's orchestration stays off the page's main thread. The page receives
 * finished results only, with their simulation passes (RespondOptions.simulations), a strike's
 * and a click's hit's alike, for the page's ghosts of simulations 1 and 2.
 *
 * In:  { id, type: 'init', library } | { id, type: 'respond', scenario } | { id, type: 'impulse', hit }
 *      | { id, type: 'library', library }
 *      | { id, type: 'crash', worker }   (test hook: a crash of the physics or search worker)
 * Out: { id, ok: true, result?, crashed? } | { id, ok: false, message } | { type: 'worker-error', message }
 */
import type { MotionLibrary } from '../core/motion/clip.ts';
import type { Responder } from '../core/response/responder.ts';
import type { ImpulseScenario, ResponseResult, Scenario } from '../core/response/types.ts';
import { createResponder } from '../index.ts';
import { crashWorker, trackWorkers } from './worker-registry.ts';

export type HostRequest =
  | { id: number; type: 'init'; library: MotionLibrary }
  | { id: number; type: 'respond'; scenario: Scenario }
  /** A click's hit: respondToImpulse. */
  | { id: number; type: 'impulse'; hit: ImpulseScenario }
  | { id: number; type: 'library'; library: MotionLibrary }
  | { id: number; type: 'crash'; worker: string };

export type HostReply =
  | { id: number; ok: true; result?: ResponseResult; crashed?: boolean }
  | { id: number; ok: false; message: string }
  | { type: 'worker-error'; message: string };

// before the responder starts its workers, so that the crash hook can find them
trackWorkers();
let responder: Responder | null = null;
const reply = (m: HostReply, transfer: Transferable[] = []): void => postMessage(m, { transfer });

addEventListener('message', (e: MessageEvent<HostRequest>) => {
  const m = e.data;
  void (async () => {
    try {
      switch (m.type) {
        case 'init':
          responder = createResponder({ library: m.library, mode: 'workers' });
          responder.onWorkerError((message) => reply({ type: 'worker-error', message }));
          await responder.ready();
          reply({ id: m.id, ok: true });
          return;
        case 'respond': {
          if (!responder) throw new Error('Burst.App: responder host: respond before init');
          // with the simulations' poses, for the ghosts of simulations 1 and 2 (the response is the same)
          const result = await responder.respond(m.scenario, { simulations: true });
          const sims = result.simulations ? [result.simulations.sim1.poses.buffer, result.simulations.sim2.poses.buffer] : [];
          reply({ id: m.id, ok: true, result }, [result.recipient.poses.buffer, result.attacker.poses.buffer, ...sims]);
          return;
        }
        case 'impulse': {
          if (!responder) throw new Error('Burst.App: responder host: impulse before init');
          const result = await responder.respondToImpulse(m.hit, { simulations: true });
          const sims = result.simulations ? [result.simulations.sim1.poses.buffer, result.simulations.sim2.poses.buffer] : [];
          reply({ id: m.id, ok: true, result }, [result.recipient.poses.buffer, ...sims]);
          return;
        }
        case 'library':
          if (!responder) throw new Error('Burst.App: responder host: library before init');
          await responder.setLibrary(m.library);
          reply({ id: m.id, ok: true });
          return;
        case 'crash':
          reply({ id: m.id, ok: true, crashed: crashWorker(m.worker) });
          return;
      }
    } catch (err) {
      reply({ id: m.id, ok: false, message: err instanceof Error ? err.message : String(err) });
    }
  })();
});
