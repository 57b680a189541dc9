/**
 * Where the page gets its responder: the library's createResponder (src/index.ts), which runs the
 * physics in one Web Worker and the search in a second. Returns null when this build has none, so
 * the page can say so and play the clips kinematically instead.
 */
import type { CharacterDefinition } from '../core/character/types.ts';
import type { MotionLibrary } from '../core/motion/clip.ts';
import type { PageResponder } from './session.ts';

export interface WorkerTrouble {
  /** Which worker, e.g. "physics" or "search". */
  worker: string;
  message: string;
}

export async function startResponder(
  _library: MotionLibrary,
  _character: CharacterDefinition,
  _onWorkerError: (t: WorkerTrouble) => void,
): Promise<PageResponder | null> {
  return null;
}
