/**
 * The physics worker: Bullet's btMultiBody in wasm, running whole simulation passes
 * (src/core/response/passes.ts) on request. One pass at a time; records come back transferred. A
 * pass's head (pass-head.ts) stays here, kept by id, for the pass that resumes it. In Node it runs
 * as a worker thread (node-physics.ts).
 */
import type { CharacterDefinition } from '../core/character/types.ts';
import { loadPhysics } from '../core/physics/index.ts';
import { LocalPhysics } from '../core/response/local.ts';
import { listen, type Reply } from './listen.ts';
import type { PhysicsReply, PhysicsRequest } from './protocol.ts';

// Written inline so that the bundler ships the module as an asset next to this worker.
const WASM_URL = new URL('../../wasm/dist/burst_physics.wasm', import.meta.url);

let local: Promise<LocalPhysics> | null = null;

async function init(character: CharacterDefinition): Promise<LocalPhysics> {
  const physics = await loadPhysics(WASM_URL);
  return new LocalPhysics(physics, character);
}

function serve(reply: Reply<PhysicsReply>, msg: PhysicsRequest): void {
  void (async () => {
    try {
      switch (msg.type) {
        case 'init': {
          local = init(msg.character);
          await local;
          reply({ type: 'ready', id: msg.id });
          return;
        }
        case 'run': {
          if (!local) throw new Error('Burst.PhysicsWorker: run before init');
          const rec = (await local).runSync(msg.spec, msg.from);
          reply({ type: 'ran', id: msg.id, record: rec }, [
            rec.recipientPoses.buffer,
            rec.recipientBodies.buffer,
            rec.torqueNorm.buffer,
            rec.attackerPoses.buffer,
          ]);
          return;
        }
        case 'head': {
          if (!local) throw new Error('Burst.PhysicsWorker: head before init');
          reply({ type: 'kept', id: msg.id, head: (await local).headSync(msg.spec, msg.ticks) });
          return;
        }
        default: {
          const never: never = msg;
          throw new Error(`Burst.PhysicsWorker: unknown message ${JSON.stringify(never)}`);
        }
      }
    } catch (err) {
      reply({ type: 'error', id: msg.id, message: (err as Error).message });
    }
  })();
}

listen<PhysicsRequest, PhysicsReply>('Burst.PhysicsWorker: physics.worker.ts', (msg, reply) => serve(reply, msg));
