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
import { listen } from './listen.ts';
import type { SearchRequest } from './protocol.ts';

const core = new SearchWorkerCore();

listen<SearchRequest, unknown>('Burst.Search: search.worker.ts', (msg, reply) => reply(core.handle(msg)));
