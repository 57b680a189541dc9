/**
 * Bench only: a Responder in the page's arrangement, in Node: the physics in a worker thread
 * (src/workers/node-physics.ts), the search in another (core/search/node-worker.ts), the pipeline
 * on the calling thread, so that simulation 2's head runs beside the search (pass-head.ts). The
 * threads run the TypeScript source through tsx, so this stays out of the package.
 */
import { HUMANOID } from '../src/core/character/humanoid.ts';
import type { MotionLibrary } from '../src/core/motion/clip.ts';
import { Responder, type ResponderServices } from '../src/core/response/responder.ts';
import type { ResponseOptions } from '../src/core/response/options.ts';
import { DEFAULT_DATABASE_OPTIONS } from '../src/core/search/database.ts';
import { createNodeSearchClient } from '../src/core/search/node-worker.ts';
import { createNodePhysicsClient } from '../src/workers/node-physics.ts';

/** The physics and the search, each in a worker thread of its own, up and loaded; free() ends both. */
export async function threadServices(library: MotionLibrary): Promise<ResponderServices> {
  const physics = createNodePhysicsClient(HUMANOID);
  const search = createNodeSearchClient();
  await Promise.all([physics.warm(), search.setLibrary(library, HUMANOID, DEFAULT_DATABASE_OPTIONS, false)]);
  return {
    physics,
    search: { query: (q, o) => search.query(q, o) },
    searchWindowFrames: DEFAULT_DATABASE_OPTIONS.windowFrames,
    searchRate: DEFAULT_DATABASE_OPTIONS.rate,
    free: () => {
      physics.free();
      search.close();
    },
  };
}

export async function threadsResponder(library: MotionLibrary, options?: Partial<ResponseOptions>): Promise<Responder> {
  return new Responder({ library, options }, Promise.resolve(await threadServices(library)));
}
