/**
 * The search worker's core, shared by every way of running it (a browser module worker, a Node
 * worker thread, or in-process): it answers SearchRequest messages with SearchReply messages.
 * Pure TypeScript, no DOM; errors become `search/error` replies carrying the thrown message.
 */
import { BODY_FRAME_STRIDE } from '../character/layout.ts';
import type { Clip, MotionLibrary } from '../motion/clip.ts';
import type { SearchClipHeader, SearchReply, SearchRequest } from './messages.ts';
import { buildSearchDatabase } from './database.ts';
import { MotionSearcher } from './search.ts';

const E = 'Burst.Search';

/** Rebuilds a MotionLibrary (bodies only; poses left empty) from the packed form of setLibrary. */
export function unpackLibrary(bodies: Float32Array, clips: SearchClipHeader[]): MotionLibrary {
  const out: Clip[] = [];
  for (let c = 0; c < clips.length; c++) {
    const h = clips[c]!;
    const n = h.frameCount * BODY_FRAME_STRIDE;
    if (!Number.isInteger(h.offset) || h.offset < 0 || h.offset + n > bodies.length) {
      throw new Error(
        `${E}: setLibrary: clip ${c} "${h.name}": ${h.frameCount} frames at offset ${h.offset} run past the ${bodies.length} floats sent`,
      );
    }
    out.push({
      name: h.name,
      fps: h.fps,
      frameCount: h.frameCount,
      mirrored: h.mirrored,
      source: '',
      poses: new Float32Array(0),
      bodies: bodies.subarray(h.offset, h.offset + n),
    });
  }
  return { clips: out };
}

/**
 * Packs a library's bodies into one new Float32Array (a copy, so it can be transferred without
 * detaching the caller's clips) and the clip headers that locate each clip in it. When `shared` is
 * true and SharedArrayBuffer is available, the copy lives in a SharedArrayBuffer.
 */
export function packLibrary(library: MotionLibrary, shared = false): { bodies: Float32Array; clips: SearchClipHeader[] } {
  let total = 0;
  for (const c of library.clips) total += c.bodies.length;
  const useShared = shared && typeof SharedArrayBuffer !== 'undefined';
  const bodies = useShared ? new Float32Array(new SharedArrayBuffer(total * 4)) : new Float32Array(total);
  const clips: SearchClipHeader[] = [];
  let o = 0;
  for (const c of library.clips) {
    bodies.set(c.bodies, o);
    clips.push({ name: c.name, fps: c.fps, frameCount: c.frameCount, mirrored: c.mirrored, offset: o });
    o += c.bodies.length;
  }
  return { bodies, clips };
}

export class SearchWorkerCore {
  private searcher: MotionSearcher | null = null;

  /** Answers one request. Never throws: failures come back as `search/error`. */
  handle(msg: SearchRequest): SearchReply {
    const id = typeof msg?.id === 'number' ? msg.id : -1;
    try {
      switch (msg?.type) {
        case 'search/setLibrary': {
          const t0 = performance.now();
          const lib = unpackLibrary(msg.bodies, msg.clips);
          // A failed build keeps the database that was already loaded.
          const db = buildSearchDatabase(lib, msg.character, msg.options ?? {});
          this.searcher = new MotionSearcher(db);
          return {
            type: 'search/ready',
            id,
            info: {
              clips: db.clipNames.length,
              frames: db.frameCount,
              windows: db.windowCount,
              uniqueFrames: db.clusterCount,
              rate: db.rate,
              windowFrames: db.windowFrames,
              buildMs: performance.now() - t0,
            },
          };
        }
        case 'search/query': {
          if (this.searcher === null) throw new Error(`${E}: query before setLibrary: send the library first`);
          const t0 = performance.now();
          const result = this.searcher.search(msg.query, msg.options ?? {});
          return { type: 'search/result', id, result, ms: performance.now() - t0 };
        }
        default:
          throw new Error(`${E}: worker: unknown message type "${String((msg as { type?: unknown })?.type)}"`);
      }
    } catch (err) {
      return { type: 'search/error', id, message: err instanceof Error ? err.message : String(err) };
    }
  }
}
