/**
 * Per-call restriction of the clips a response may return to (Responder.respond's `clips` and
 * `mirrored`): the search runs over a database of the allowed clips only, built on the first call
 * with that set and kept for later ones. The scenario's own clips need not be among them.
 */
import type { Clip, MotionLibrary } from '../motion/clip.ts';
import { echo } from '../echo.ts';

const E = 'Burst.Respond';

export interface MatchFilter {
  /** The clips the found clip may be: library clip names, or a test on each clip. Default: every clip. */
  clips?: readonly string[] | ((clip: Clip) => boolean);
  /** false: no mirrored copy (a clip whose `mirrored` is true) may be found. Default true. */
  mirrored?: boolean;
}

/**
 * The library of the clips `filter` allows and a key naming that set, or null when it allows
 * every clip (the responder's own database serves). Throws `Burst.Respond: clips: ...` for a name
 * not in the library and for a filter that allows no clip.
 */
export function filterLibrary(library: MotionLibrary, filter: MatchFilter | undefined): { library: MotionLibrary; key: string } | null {
  if (filter === undefined || (filter.clips === undefined && filter.mirrored !== false)) return null;
  if (typeof filter !== 'object' || filter === null) throw new Error(`${E}: expected a filter ({ clips?, mirrored? }), got ${String(filter)}`);
  let keep: (c: Clip) => boolean;
  const f = filter.clips;
  if (f === undefined) keep = () => true;
  else if (typeof f === 'function') keep = f;
  else if (Array.isArray(f)) {
    const names = new Set(library.clips.map((c) => c.name));
    for (const n of f) {
      if (typeof n !== 'string' || !names.has(n)) throw new Error(`${E}: clips: no clip "${echo(String(n))}" in the library`);
    }
    const wanted = new Set(f);
    keep = (c) => wanted.has(c.name);
  } else throw new Error(`${E}: clips: expected clip names or a function of a clip, got ${typeof f}`);
  const clips = library.clips.filter((c) => keep(c) && !(filter.mirrored === false && c.mirrored));
  if (clips.length === 0) throw new Error(`${E}: clips: the filter allows no clip of the library's ${library.clips.length}`);
  if (clips.length === library.clips.length) return null;
  return { library: { clips }, key: clips.map((c) => c.name).join('\n') };
}
