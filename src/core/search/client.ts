/**
 * SearchClient: the caller's side of the search worker, usable from the page and from Node. The
 * library is sent once (setLibrary, a transferred copy or a SharedArrayBuffer); each query then
 * carries only its trajectory. Requests have ids; replies resolve or reject the matching Promise
 * with the worker's own error message. A worker that dies (an uncaught error, a message that
 * cannot be read, or its thread exiting) rejects everything pending and every later call with a
 * `Burst.Search: worker died: ...` error; `dead` then holds the reason.
 *
 * The transport is an endpoint: browserWorkerEndpoint (a Worker), nodeWorkerEndpoint (a
 * worker_threads Worker), or inProcessEndpoint (the same SearchWorkerCore in this thread, replies
 * delivered asynchronously).
 */
import type { CharacterDefinition } from '../character/types.ts';
import type { MotionLibrary } from '../motion/clip.ts';
import type { SearchLibraryInfo, SearchReply, SearchRequest } from './messages.ts';
import type { DatabaseOptions } from './database.ts';
import type { SearchOptions, SearchQuery } from './query.ts';
import type { SearchResult } from './search.ts';
import { SearchWorkerCore, packLibrary } from './service.ts';

export interface SearchEndpoint {
  post(msg: SearchRequest, transfer: ArrayBuffer[]): void;
  /** Called once by the client with its handlers. */
  listen(onReply: (msg: SearchReply) => void, onDead: (reason: string) => void): void;
  terminate(): void;
}

/** The structural part of a browser Worker the endpoint uses. */
interface BrowserWorkerLike {
  postMessage(msg: unknown, transfer: Transferable[]): void;
  addEventListener(type: 'message', fn: (e: MessageEvent) => void): void;
  addEventListener(type: 'error' | 'messageerror', fn: (e: Event) => void): void;
  terminate(): void;
}

export function browserWorkerEndpoint(worker: BrowserWorkerLike): SearchEndpoint {
  return {
    post: (msg, transfer) => worker.postMessage(msg, transfer),
    listen(onReply, onDead) {
      worker.addEventListener('message', (e: MessageEvent) => onReply(e.data as SearchReply));
      worker.addEventListener('error', (e: Event) => {
        e.preventDefault();
        onDead((e as ErrorEvent).message || 'uncaught error in the worker');
      });
      worker.addEventListener('messageerror', () => onDead('a reply could not be read'));
    },
    terminate: () => worker.terminate(),
  };
}

/** The structural part of a node:worker_threads Worker the endpoint uses. */
interface NodeWorkerLike {
  postMessage(msg: unknown, transfer?: readonly ArrayBuffer[]): void;
  on(ev: 'message', fn: (msg: unknown) => void): unknown;
  on(ev: 'error', fn: (err: Error) => void): unknown;
  on(ev: 'exit', fn: (code: number) => void): unknown;
  on(ev: 'messageerror', fn: (err: Error) => void): unknown;
  terminate(): unknown;
}

export function nodeWorkerEndpoint(worker: NodeWorkerLike): SearchEndpoint {
  return {
    post: (msg, transfer) => worker.postMessage(msg, transfer),
    listen(onReply, onDead) {
      worker.on('message', (m) => onReply(m as SearchReply));
      worker.on('error', (err) => onDead(err.message));
      worker.on('messageerror', (err) => onDead(`a reply could not be read: ${err.message}`));
      worker.on('exit', (code) => onDead(`the worker thread exited with code ${code}`));
    },
    terminate: () => void worker.terminate(),
  };
}

/** Runs the worker core in this thread; replies arrive on a later macrotask, as from a worker. */
export function inProcessEndpoint(): SearchEndpoint {
  const core = new SearchWorkerCore();
  let onReply: ((msg: SearchReply) => void) | null = null;
  let alive = true;
  return {
    post(msg) {
      setTimeout(() => {
        if (alive && onReply) onReply(core.handle(msg));
      }, 0);
    },
    listen(r) {
      onReply = r;
    },
    terminate() {
      alive = false;
    },
  };
}

interface Pending {
  resolve: (msg: SearchReply) => void;
  reject: (err: Error) => void;
}

export class SearchClient {
  private readonly endpoint: SearchEndpoint;
  private readonly pending = new Map<number, Pending>();
  private nextId = 1;
  private reason: string | null = null;

  constructor(endpoint: SearchEndpoint) {
    this.endpoint = endpoint;
    endpoint.listen(
      (msg) => this.reply(msg),
      (why) => this.die(why),
    );
  }

  /** Null while the worker lives; the reason once it died or was closed. */
  get dead(): string | null {
    return this.reason;
  }

  /**
   * Sends the library once (bodies only). With `shared`, the bodies go in a SharedArrayBuffer when
   * the page is cross-origin isolated; otherwise a packed copy is transferred. Resolves when the
   * worker has built its database; a failed build rejects and keeps the previous one.
   */
  async setLibrary(
    library: MotionLibrary,
    character: CharacterDefinition,
    options: Partial<DatabaseOptions> = {},
    shared = false,
  ): Promise<SearchLibraryInfo> {
    const { bodies, clips } = packLibrary(library, shared);
    const transfer = bodies.buffer instanceof ArrayBuffer ? [bodies.buffer] : [];
    const r = await this.send({ type: 'search/setLibrary', id: 0, bodies, clips, character, options }, transfer);
    if (r.type !== 'search/ready') throw new Error(`Burst.Search: worker: unexpected reply ${r.type} to setLibrary`);
    return r.info;
  }

  /** Runs one search in the worker. The trajectory is copied, not transferred. */
  async query(query: SearchQuery, options: Partial<SearchOptions> = {}): Promise<SearchResult & { ms: number }> {
    const r = await this.send({ type: 'search/query', id: 0, query, options }, []);
    if (r.type !== 'search/result') throw new Error(`Burst.Search: worker: unexpected reply ${r.type} to a query`);
    return { ...r.result, ms: r.ms };
  }

  /** Stops the worker; pending and later calls reject. Idempotent. */
  close(): void {
    if (this.reason !== null) return;
    this.endpoint.terminate();
    this.die('closed by the client');
  }

  private send(msg: SearchRequest, transfer: ArrayBuffer[]): Promise<SearchReply> {
    if (this.reason !== null) return Promise.reject(new Error(`Burst.Search: worker died: ${this.reason}`));
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject });
      try {
        this.endpoint.post({ ...msg, id }, transfer);
      } catch (err) {
        this.pending.delete(id);
        reject(err instanceof Error ? err : new Error(String(err)));
      }
    });
  }

  private reply(msg: SearchReply): void {
    const p = this.pending.get(msg.id);
    if (!p) return;
    this.pending.delete(msg.id);
    if (msg.type === 'search/error') p.reject(new Error(msg.message));
    else p.resolve(msg);
  }

  private die(why: string): void {
    if (this.reason !== null) return;
    this.reason = why;
    const err = new Error(`Burst.Search: worker died: ${why}`);
    for (const p of this.pending.values()) p.reject(err);
    this.pending.clear();
  }
}
