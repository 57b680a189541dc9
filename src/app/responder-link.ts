/**
 * Where the page gets its responder: the library's createResponder (src/index.ts), which runs the
 * physics in one Web Worker and the search in a second, and replaces a worker that dies. The page
 * hears of each death through onWorkerError.
 */
import type { CharacterDefinition } from '../core/character/types.ts';
import type { MotionLibrary } from '../core/motion/clip.ts';
import { createResponder } from '../index.ts';
import type { PageResponder } from './session.ts';

export interface WorkerTrouble {
  /** Which worker: "physics" or "search". */
  worker: string;
  message: string;
}

export async function startResponder(
  library: MotionLibrary,
  character: CharacterDefinition,
  onWorkerError: (t: WorkerTrouble) => void,
): Promise<PageResponder> {
  const responder = createResponder({ library, character });
  responder.onWorkerError((message) => onWorkerError({ worker: /search/i.test(message) ? 'search' : 'physics', message }));
  return responder;
}
