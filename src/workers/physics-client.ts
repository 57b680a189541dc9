/**
 * The page's side of the physics worker: a PhysicsService whose passes run in physics.worker.ts.
 * If the worker dies, pending passes fail with a message that says so, `onCrash` is told, and the
 * next pass starts a fresh worker.
 */
import type { CharacterDefinition } from '../core/character/types.ts';
import type { PassRecord, PassSpec } from '../core/response/passes.ts';
import type { HeadRef, PhysicsService } from '../core/response/options.ts';
import type { PhysicsReply, PhysicsRequest } from './protocol.ts';

type Pending = { resolve: (v: PhysicsReply) => void; reject: (e: Error) => void };

export class PhysicsWorkerClient implements PhysicsService {
  readonly character: CharacterDefinition;
  /** Called with a message when the worker dies (it is restarted on the next request). */
  onCrash: ((message: string) => void) | null = null;
  #make: () => Worker;
  #worker: Worker | null = null;
  #ready: Promise<void> | null = null;
  #pending = new Map<number, Pending>();
  #nextId = 1;
  #freed = false;

  /** `make` creates the worker, e.g. () => new Worker(new URL('./physics.worker.ts', import.meta.url), { type: 'module' }). */
  constructor(character: CharacterDefinition, make: () => Worker) {
    this.character = character;
    this.#make = make;
  }

  #start(): Promise<void> {
    if (this.#ready) return this.#ready;
    const w = this.#make();
    this.#worker = w;
    w.onmessage = (e: MessageEvent<PhysicsReply>) => {
      const p = this.#pending.get(e.data.id);
      if (!p) return;
      this.#pending.delete(e.data.id);
      if (e.data.type === 'error') p.reject(new Error(e.data.message));
      else p.resolve(e.data);
    };
    const crash = (why: string) => {
      if (this.#worker !== w) return;
      this.#worker = null;
      this.#ready = null;
      w.terminate();
      const err = new Error(`Burst.PhysicsWorker: the physics worker died (${why}); it restarts on the next request`);
      for (const p of this.#pending.values()) p.reject(err);
      this.#pending.clear();
      this.onCrash?.(err.message);
    };
    w.onerror = (e) => {
      e.preventDefault?.();
      crash(e.message || 'error');
    };
    w.onmessageerror = () => crash('a message could not be read');
    this.#ready = this.#send({ type: 'init', id: 0, character: this.character }).then(() => undefined);
    return this.#ready;
  }

  #send(msg: PhysicsRequest): Promise<PhysicsReply> {
    const id = this.#nextId++;
    return new Promise((resolve, reject) => {
      this.#pending.set(id, { resolve, reject });
      this.#worker!.postMessage({ ...msg, id });
    });
  }

  /** Starts the worker and loads the physics module in it now, rather than at the first pass. */
  async warm(): Promise<void> {
    if (this.#freed) throw new Error('Burst.PhysicsWorker: used after free()');
    await this.#start();
  }

  async run(spec: PassSpec, from?: HeadRef | null): Promise<PassRecord> {
    if (this.#freed) throw new Error('Burst.PhysicsWorker: used after free()');
    await this.#start();
    const r = await this.#send({ type: 'run', id: 0, spec, from: from ?? null });
    if (r.type !== 'ran') throw new Error(`Burst.PhysicsWorker: unexpected reply ${r.type}`);
    return r.record;
  }

  /** Runs and keeps a pass's head in the worker (PhysicsService.head); a restarted worker has none, and a pass from one runs whole. */
  async head(spec: PassSpec, ticks: number): Promise<HeadRef> {
    if (this.#freed) throw new Error('Burst.PhysicsWorker: used after free()');
    await this.#start();
    const r = await this.#send({ type: 'head', id: 0, spec, ticks });
    if (r.type !== 'kept') throw new Error(`Burst.PhysicsWorker: unexpected reply ${r.type}`);
    return r.head;
  }

  /** Kills the worker (for tests of the restart path). */
  kill(): void {
    const w = this.#worker;
    if (!w) return;
    w.onerror?.(new ErrorEvent('error', { message: 'killed' }));
  }

  /** Terminates the worker. MUST be called when done; idempotent. */
  free(): void {
    this.#freed = true;
    this.#worker?.terminate();
    this.#worker = null;
    this.#ready = null;
    for (const p of this.#pending.values()) p.reject(new Error('Burst.PhysicsWorker: freed'));
    this.#pending.clear();
  }
}
