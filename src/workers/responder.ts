/**
 * The page's responder: the physics in one Web Worker (physics.worker.ts), the search in a second
 * (search.worker.ts), the pipeline on the calling thread (it only orchestrates: every long
 * computation runs in a worker). The library goes to the search worker once, shared when the page
 * is cross-origin isolated. A worker that dies is reported through onWorkerError and replaced on the
 * next request (the search worker gets the library again).
 */
import { HUMANOID } from '../core/character/humanoid.ts';
import type { MotionLibrary } from '../core/motion/clip.ts';
import { Responder, type ResponderConfig, type ResponderServices } from '../core/response/responder.ts';
import { browserWorkerEndpoint, SearchClient } from '../core/search/client.ts';
import { DEFAULT_DATABASE_OPTIONS, type DatabaseOptions } from '../core/search/database.ts';
import type { SearchOptions, SearchQuery } from '../core/search/query.ts';
import { PhysicsWorkerClient } from './physics-client.ts';

export function createWorkerResponder(config: ResponderConfig & { database?: Partial<DatabaseOptions> }): Responder {
  const character = config.character ?? HUMANOID;
  const db = { ...DEFAULT_DATABASE_OPTIONS, ...config.database };
  const listeners: ((message: string) => void)[] = [];
  const tell = (m: string) => listeners.forEach((f) => f(m));

  const physics = new PhysicsWorkerClient(character, () => new Worker(new URL('./physics.worker.ts', import.meta.url), { type: 'module' }));
  physics.onCrash = tell;

  let library: MotionLibrary = config.library;
  let current: Promise<SearchClient> | null = null;
  const shared = typeof crossOriginIsolated !== 'undefined' && crossOriginIsolated;
  const searchWorker = () => new Worker(new URL('./search.worker.ts', import.meta.url), { type: 'module' });
  const startSearch = (): Promise<SearchClient> => {
    const client = new SearchClient(browserWorkerEndpoint(searchWorker()));
    const ready = client.setLibrary(library, character, db, shared).then(() => client);
    current = ready;
    ready.catch(() => {
      if (current === ready) current = null;
    });
    return ready;
  };
  const search = async (): Promise<SearchClient> => {
    const c = current ? await current : null;
    if (c && c.dead === null) return c;
    if (c) tell(`Burst.Search: the search worker died (${c.dead}); starting a new one`);
    return startSearch();
  };

  const services: ResponderServices = {
    physics,
    search: {
      async query(q: SearchQuery, o?: Partial<SearchOptions>) {
        const c = await search();
        try {
          return await c.query(q, o);
        } catch (e) {
          if (c.dead !== null) current = null;
          throw e;
        }
      },
      async setLibrary(lib: MotionLibrary) {
        const c = await search();
        await c.setLibrary(lib, character, db, shared);
        library = lib;
      },
    },
    // A worker of its own for a per-call clip filter's library (the responder keeps a few).
    async searchOver(lib: MotionLibrary) {
      const client = new SearchClient(browserWorkerEndpoint(searchWorker()));
      try {
        await client.setLibrary(lib, character, db, false);
      } catch (e) {
        client.close();
        throw e;
      }
      return { query: (q: SearchQuery, o?: Partial<SearchOptions>) => client.query(q, o), free: () => client.close() };
    },
    searchWindowFrames: db.windowFrames,
    searchRate: db.rate,
    // Both workers up, the physics module loaded in one and the database built in the other.
    async warm() {
      await Promise.all([physics.warm(), search()]);
    },
    onWorkerError: (f) => listeners.push(f),
    free() {
      physics.free();
      void current?.then((c) => c.close(), () => undefined);
      current = null;
    },
  };
  startSearch();
  return new Responder({ ...config, character }, Promise.resolve(services));
}
