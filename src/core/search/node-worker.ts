/**
 * Node only: starts src/workers/search.worker.ts as a worker thread and wraps it in a SearchClient.
 * The worker runs from the TypeScript source through tsx's loader (registered inside the thread),
 * so it runs the very code the page's module worker runs.
 */
import { Worker } from 'node:worker_threads';
import { SearchClient, nodeWorkerEndpoint } from './client.ts';

/** The worker thread itself (for callers that want to watch or kill it). */
export function startSearchWorkerThread(): Worker {
  const entry = new URL('../../workers/search.worker.ts', import.meta.url).href;
  const tsx = import.meta.resolve('tsx/esm/api');
  const boot = `import(${JSON.stringify(tsx)}).then((api) => { api.register(); return import(${JSON.stringify(entry)}); })`;
  return new Worker(boot, { eval: true });
}

/** A SearchClient talking to a fresh worker thread. Call close() when done. */
export function createNodeSearchClient(): SearchClient {
  return new SearchClient(nodeWorkerEndpoint(startSearchWorkerThread()));
}
