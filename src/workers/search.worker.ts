/**
 * The search worker: answers protocol.ts search messages with the shared SearchWorkerCore.
 *
 * In the page it runs as a module worker:
 *   new Worker(new URL('./search.worker.ts', import.meta.url), { type: 'module' })
 * In Node it runs as a worker thread (parentPort), e.g. with tsx:
 *   new Worker(new URL('./search.worker.ts', import.meta.url), { execArgv: ['--import', 'tsx'] })
 * Anything the core does not catch reaches the host as the worker's 'error' event, which
 * SearchClient treats as a dead worker.
 */
import { SearchWorkerCore } from '../core/search/service.ts';
import type { SearchRequest } from './protocol.ts';

const core = new SearchWorkerCore();

interface Port {
  postMessage(msg: unknown): void;
}

function serve(port: Port, msg: SearchRequest): void {
  port.postMessage(core.handle(msg));
}

const g = globalThis as unknown as {
  WorkerGlobalScope?: unknown;
  addEventListener?: (type: 'message', fn: (e: { data: SearchRequest }) => void) => void;
  postMessage?: (msg: unknown) => void;
};

if (typeof g.WorkerGlobalScope !== 'undefined' && typeof g.addEventListener === 'function') {
  const self = g as Required<Pick<typeof g, 'addEventListener' | 'postMessage'>>;
  self.addEventListener('message', (e) => serve({ postMessage: (m) => self.postMessage(m) }, e.data));
} else {
  // Node: the module name is not a literal, so the page's bundler leaves it alone. No top-level
  // await, so that a game's bundler may emit this worker in any format (vite's default is iife).
  // Messages that arrive before the listener is attached wait in the port's queue.
  const mod = 'node:worker_threads';
  void (import(/* @vite-ignore */ mod) as Promise<typeof import('node:worker_threads')>).then(({ parentPort }) => {
    if (parentPort === null) throw new Error('Burst.Search: search.worker.ts must run as a worker, not as the main thread');
    const port = parentPort;
    port.on('message', (msg: SearchRequest) => serve(port, msg));
  });
}
