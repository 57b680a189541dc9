/**
 * Where the page gets its responder. INTERIM: until the library's createResponder (src/index.ts,
 * physics in one Web Worker and search in a second) lands, the in-process responder runs whole in
 * one worker (interim-responder.worker.ts). If that worker dies, the page is told and the next
 * request starts a new one with the same library.
 */
import type { CharacterDefinition } from '../core/character/types.ts';
import type { MotionLibrary } from '../core/motion/clip.ts';
import type { ResponseResult, Scenario } from '../core/response/types.ts';
import type { InterimReply, InterimRequest } from './interim-responder.worker.ts';
import type { PageResponder } from './session.ts';

export interface WorkerTrouble {
  /** Which worker, e.g. "physics" or "search". */
  worker: string;
  message: string;
}

class InterimResponder implements PageResponder {
  private worker: Worker | null = null;
  private nextId = 1;
  private readonly waiting = new Map<number, { resolve: (r: InterimReply) => void }>();

  constructor(private library: MotionLibrary, private readonly onTrouble: (t: WorkerTrouble) => void) {}

  private start(): Worker {
    if (this.worker) return this.worker;
    const w = new Worker(new URL('./interim-responder.worker.ts', import.meta.url), { type: 'module', name: 'burst-responder' });
    w.onmessage = (e: MessageEvent<InterimReply>) => {
      const p = this.waiting.get(e.data.id);
      this.waiting.delete(e.data.id);
      p?.resolve(e.data);
    };
    w.onerror = (e) => {
      e.preventDefault();
      const message = `Burst.App: the responder worker died (${e.message || 'error'}); a new one starts with the next request`;
      w.terminate();
      if (this.worker === w) this.worker = null;
      for (const [id, p] of this.waiting) p.resolve({ id, ok: false, message });
      this.waiting.clear();
      this.onTrouble({ worker: 'responder', message: e.message || 'error' });
    };
    this.worker = w;
    this.call(w, { id: 0, type: 'library', library: this.library });
    return w;
  }

  private call(w: Worker, req: InterimRequest): Promise<InterimReply> {
    const id = this.nextId++;
    return new Promise((resolve) => {
      this.waiting.set(id, { resolve });
      w.postMessage({ ...req, id });
    });
  }

  async respond(scenario: Scenario): Promise<ResponseResult> {
    const r = await this.call(this.start(), { id: 0, type: 'respond', scenario });
    if (!r.ok) throw new Error(r.message);
    return r.result!;
  }

  async setLibrary(library: MotionLibrary): Promise<void> {
    this.library = library;
    const r = await this.call(this.start(), { id: 0, type: 'library', library });
    if (!r.ok) throw new Error(r.message);
  }

  /** Test hook: makes the worker fail as if it had crashed. */
  crash(): void {
    this.worker?.postMessage({ id: 0, type: 'crash' } satisfies InterimRequest);
  }

  free(): void {
    this.worker?.terminate();
    this.worker = null;
  }
}

export async function startResponder(
  library: MotionLibrary,
  _character: CharacterDefinition,
  onWorkerError: (t: WorkerTrouble) => void,
): Promise<PageResponder | null> {
  return new InterimResponder(library, onWorkerError);
}
