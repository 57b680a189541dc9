/**
 * How a Burst worker hears its requests and answers them, in a page (a module worker's global
 * scope) and in Node (a worker thread's parentPort), for physics.worker.ts and search.worker.ts.
 */

/** Posts a reply, with the buffers to transfer. */
export type Reply<T> = (message: T, transfer?: Transferable[]) => void;

/**
 * Calls `handle` with each request and a way to reply. `name` says which worker refuses to run as
 * Node's main thread. In Node the module name is not a literal, so that the page's bundler leaves it
 * alone, and there is no top-level await, so that a game's bundler may emit the worker in any format
 * (vite's default is iife); messages that arrive before the listener is attached wait in the port.
 */
export function listen<Req, Rep>(name: string, handle: (request: Req, reply: Reply<Rep>) => void): void {
  const g = globalThis as unknown as {
    WorkerGlobalScope?: unknown;
    addEventListener?: (type: 'message', fn: (e: { data: Req }) => void) => void;
    postMessage?: (m: Rep, transfer?: Transferable[]) => void;
  };
  if (typeof g.WorkerGlobalScope !== 'undefined' && typeof g.addEventListener === 'function') {
    const self = g as Required<Pick<typeof g, 'addEventListener' | 'postMessage'>>;
    const reply: Reply<Rep> = (m, transfer) => self.postMessage(m, transfer ?? []);
    self.addEventListener('message', (e) => handle(e.data, reply));
    return;
  }
  const mod = 'node:worker_threads';
  void (import(/* @vite-ignore */ mod) as Promise<typeof import('node:worker_threads')>).then(({ parentPort }) => {
    if (parentPort === null) throw new Error(`${name} must run as a worker, not as the main thread`);
    const port = parentPort;
    const reply: Reply<Rep> = (m, transfer) => port.postMessage(m, (transfer ?? []) as ArrayBuffer[]);
    port.on('message', (msg: Req) => handle(msg, reply));
  });
}
