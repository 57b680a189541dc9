/**
 * The physics worker: Bullet's btMultiBody in wasm, running whole simulation passes
 * (src/core/response/passes.ts) on request. One pass at a time; records come back transferred. A
 * pass's head (pass-head.ts) stays here, kept by id, for the pass that resumes it. In Node it runs
 * as a worker thread (node-physics.ts).
 */
import type { CharacterDefinition } from '../core/character/types.ts';
import { loadPhysics } from '../core/physics/index.ts';
import { LocalPhysics } from '../core/response/local.ts';
import type { PhysicsReply, PhysicsRequest } from './protocol.ts';

// Written inline so that the bundler ships the module as an asset next to this worker.
const WASM_URL = new URL('../../wasm/dist/burst_physics.wasm', import.meta.url);

let local: Promise<LocalPhysics> | null = null;
interface Scope {
  postMessage(m: PhysicsReply, transfer?: Transferable[]): void;
}

async function init(character: CharacterDefinition): Promise<LocalPhysics> {
  const physics = await loadPhysics(WASM_URL);
  return new LocalPhysics(physics, character);
}

function serve(scope: Scope, msg: PhysicsRequest): void {
  void (async () => {
    try {
      switch (msg.type) {
        case 'init': {
          local = init(msg.character);
          await local;
          scope.postMessage({ type: 'ready', id: msg.id });
          return;
        }
        case 'run': {
          if (!local) throw new Error('Burst.PhysicsWorker: run before init');
          const rec = (await local).runSync(msg.spec, msg.from);
          scope.postMessage({ type: 'ran', id: msg.id, record: rec }, [
            rec.recipientPoses.buffer,
            rec.recipientBodies.buffer,
            rec.torqueNorm.buffer,
            rec.attackerPoses.buffer,
          ]);
          return;
        }
        case 'head': {
          if (!local) throw new Error('Burst.PhysicsWorker: head before init');
          scope.postMessage({ type: 'kept', id: msg.id, head: (await local).headSync(msg.spec, msg.ticks) });
          return;
        }
        default: {
          const never: never = msg;
          throw new Error(`Burst.PhysicsWorker: unknown message ${JSON.stringify(never)}`);
        }
      }
    } catch (err) {
      scope.postMessage({ type: 'error', id: msg.id, message: (err as Error).message });
    }
  })();
}

const g = globalThis as unknown as {
  WorkerGlobalScope?: unknown;
  addEventListener?: (type: 'message', fn: (e: { data: PhysicsRequest }) => void) => void;
  postMessage?: (m: PhysicsReply, transfer?: Transferable[]) => void;
};

if (typeof g.WorkerGlobalScope !== 'undefined' && typeof g.addEventListener === 'function') {
  const self = g as Required<Pick<typeof g, 'addEventListener' | 'postMessage'>>;
  const scope: Scope = { postMessage: (m, transfer) => self.postMessage(m, transfer) };
  self.addEventListener('message', (e) => serve(scope, e.data));
} else {
  // Node (node-physics.ts): a worker thread. As in search.worker.ts, the module name is not a
  // literal, so that the page's bundler leaves it alone, and there is no top-level await.
  const mod = 'node:worker_threads';
  void (import(/* @vite-ignore */ mod) as Promise<typeof import('node:worker_threads')>).then(({ parentPort }) => {
    if (parentPort === null) throw new Error('Burst.PhysicsWorker: physics.worker.ts must run as a worker, not as the main thread');
    const port = parentPort;
    const scope: Scope = { postMessage: (m, transfer) => port.postMessage(m, (transfer ?? []) as ArrayBuffer[]) };
    port.on('message', (msg: PhysicsRequest) => serve(scope, msg));
  });
}
