/**
 * Node only: the physics worker (physics.worker.ts) as a worker thread, behind the PhysicsWorkerClient
 * the page uses, so that Node runs the page's arrangement (the physics and the search each in a
 * thread of its own, the pipeline on the calling one): the bench measures it side by side with the
 * in-process one. The worker runs from the TypeScript source through tsx's loader, as the search's
 * (core/search/node-worker.ts).
 */
import { Worker } from 'node:worker_threads';
import type { CharacterDefinition } from '../core/character/types.ts';
import { PhysicsWorkerClient } from './physics-client.ts';

/** What PhysicsWorkerClient uses of a browser Worker, on a worker thread. */
function browserLike(t: Worker): globalThis.Worker {
  const w = {
    onmessage: null as ((e: { data: unknown }) => void) | null,
    onerror: null as ((e: { message: string; preventDefault(): void }) => void) | null,
    onmessageerror: null as (() => void) | null,
    postMessage: (m: unknown) => t.postMessage(m),
    terminate: () => void t.terminate(),
  };
  t.on('message', (data: unknown) => w.onmessage?.({ data }));
  t.on('error', (e: Error) => w.onerror?.({ message: e.message, preventDefault: () => undefined }));
  t.on('messageerror', () => w.onmessageerror?.());
  return w as unknown as globalThis.Worker;
}

export function createNodePhysicsClient(character: CharacterDefinition): PhysicsWorkerClient {
  return new PhysicsWorkerClient(character, () => {
    const entry = new URL('./physics.worker.ts', import.meta.url).href;
    const tsx = import.meta.resolve('tsx/esm/api');
    const boot = `import(${JSON.stringify(tsx)}).then((api) => { api.register(); return import(${JSON.stringify(entry)}); })`;
    return browserLike(new Worker(boot, { eval: true }));
  });
}
