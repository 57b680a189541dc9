/**
 * The physics worker: Bullet's btMultiBody in wasm, running whole simulation passes
 * (src/core/response/passes.ts) on request. One pass at a time; records come back transferred.
 */
import type { CharacterDefinition } from '../core/character/types.ts';
import { loadPhysics } from '../core/physics/index.ts';
import { LocalPhysics } from '../core/response/local.ts';
import type { PhysicsReply, PhysicsRequest } from './protocol.ts';

// Written inline so that the bundler ships the module as an asset next to this worker.
const WASM_URL = new URL('../../wasm/dist/burst_physics.wasm', import.meta.url);

let local: Promise<LocalPhysics> | null = null;
const scope = self as unknown as { postMessage(m: PhysicsReply, transfer?: Transferable[]): void; onmessage: ((e: MessageEvent<PhysicsRequest>) => void) | null };

async function init(character: CharacterDefinition): Promise<LocalPhysics> {
  const physics = await loadPhysics(WASM_URL);
  return new LocalPhysics(physics, character);
}

scope.onmessage = (e) => {
  const msg = e.data;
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
          const rec = (await local).runSync(msg.spec);
          scope.postMessage({ type: 'ran', id: msg.id, record: rec }, [
            rec.recipientPoses.buffer,
            rec.recipientBodies.buffer,
            rec.torqueNorm.buffer,
            rec.attackerPoses.buffer,
          ]);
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
};
