/**
 * Where the page gets its responder: the library's createResponder (src/index.ts), run in the
 * responder host worker (responder-host.worker.ts), which starts the physics and the search
 * workers itself. The page's main thread then only posts scenarios and receives results: not even
 * the pipeline's orchestration runs on it.
 *
 * Worker deaths: the responder replaces a physics or search worker that dies and reports it
 * (onWorkerError); if the host itself dies, pending requests fail with a message that says so,
 * onWorkerError is told, and the next request starts a new host with the current library.
 */
import type { MotionLibrary } from '../core/motion/clip.ts';
import type { ImpulseScenario, ResponseResult, Scenario } from '../core/response/types.ts';
import type { HostReply, HostRequest } from './responder-host.worker.ts';
import type { PageResponder } from './session.ts';

export interface WorkerTrouble {
  /** Which worker: "physics", "search" or "responder" (the host). */
  worker: string;
  message: string;
}

type Answer = Extract<HostReply, { id: number }>;
/** HostRequest without its id (the host link numbers requests). */
type Request = HostRequest extends infer R ? (R extends { id: number } ? Omit<R, 'id'> : never) : never;

class HostedResponder implements PageResponder {
  private worker: Worker | null = null;
  private ready: Promise<Answer> | null = null;
  private nextId = 1;
  private readonly waiting = new Map<number, (a: Answer) => void>();

  constructor(private library: MotionLibrary, private readonly onTrouble: (t: WorkerTrouble) => void) {}

  private start(): Promise<Answer> {
    if (this.ready) return this.ready;
    const w = new Worker(new URL('./responder-host.worker.ts', import.meta.url), { type: 'module', name: 'burst-responder' });
    this.worker = w;
    w.onmessage = (e: MessageEvent<HostReply>) => {
      const m = e.data;
      if ('type' in m) {
        this.onTrouble({ worker: /search/i.test(m.message) ? 'search' : 'physics', message: m.message });
        return;
      }
      const done = this.waiting.get(m.id);
      this.waiting.delete(m.id);
      done?.(m);
    };
    w.onerror = (e) => {
      e.preventDefault();
      if (this.worker !== w) return;
      w.terminate();
      this.worker = null;
      this.ready = null;
      const message = `Burst.App: the responder worker died (${e.message || 'error'}); a new one starts with the next request`;
      for (const [id, done] of this.waiting) done({ id, ok: false, message });
      this.waiting.clear();
      this.onTrouble({ worker: 'responder', message });
    };
    this.ready = this.send(w, { type: 'init', library: this.library });
    return this.ready;
  }

  private send(w: Worker, req: Request): Promise<Answer> {
    const id = this.nextId++;
    return new Promise((resolve) => {
      this.waiting.set(id, resolve);
      w.postMessage({ ...req, id } as HostRequest);
    });
  }

  private async call(req: Request): Promise<Extract<Answer, { ok: true }>> {
    const init = await this.start();
    if (!init.ok) {
      this.ready = null;
      throw new Error(init.message);
    }
    const a = await this.send(this.worker!, req);
    if (!a.ok) throw new Error(a.message);
    return a;
  }

  /** Starts the host (if it is not running) and resolves when its physics and search are ready; rejects with why not. */
  async whenReady(): Promise<void> {
    const init = await this.start();
    if (!init.ok) {
      this.ready = null;
      throw new Error(init.message);
    }
  }

  async respond(scenario: Scenario): Promise<ResponseResult> {
    return (await this.call({ type: 'respond', scenario })).result!;
  }

  async respondToImpulse(hit: ImpulseScenario): Promise<ResponseResult> {
    return (await this.call({ type: 'impulse', hit })).result!;
  }

  async setLibrary(library: MotionLibrary): Promise<void> {
    this.library = library;
    await this.call({ type: 'library', library });
  }

  /** Test hook: a crash of the host's physics or search worker ("physics", "search"), or of the host itself ("responder"). */
  async crash(worker: string): Promise<boolean> {
    if (worker === 'responder') {
      const w = this.worker;
      w?.dispatchEvent(new ErrorEvent('error', { message: 'Burst.App: responder worker crash requested (test hook)' }));
      return w !== null;
    }
    return (await this.call({ type: 'crash', worker })).crashed === true;
  }

  free(): void {
    this.worker?.terminate();
    this.worker = null;
    this.ready = null;
  }
}

export function startResponder(library: MotionLibrary, onWorkerError: (t: WorkerTrouble) => void): HostedResponder {
  return new HostedResponder(library, onWorkerError);
}
