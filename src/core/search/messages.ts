/**
 * The search worker's messages (search.worker.ts, service.ts, client.ts), as discriminated unions
 * on `type`: every request carries an id chosen by the sender; every reply answers one id, with
 * the result or the thrown Error's message. They live here, with the search that speaks them;
 * workers/protocol.ts re-exports them beside the physics worker's.
 */
import type { CharacterDefinition } from '../character/types.ts';
import type { DatabaseOptions } from './database.ts';
import type { SearchOptions, SearchQuery } from './query.ts';
import type { SearchResult } from './search.ts';

/** A clip of the library as sent to the search worker: its bodies are a slice of the shared array. */
export interface SearchClipHeader {
  name: string;
  /** The clip's own frame rate (fps) and frame count. */
  fps: number;
  frameCount: number;
  mirrored: boolean;
  /** Offset (in floats) of the clip's frameCount * BODY_FRAME_STRIDE body floats in `bodies`. */
  offset: number;
}

/** What the worker's database holds, for display. */
export interface SearchLibraryInfo {
  clips: number;
  /** Search-rate frames, window starts, and unique-frame clusters (kept frames). */
  frames: number;
  windows: number;
  uniqueFrames: number;
  rate: number;
  windowFrames: number;
  /** Time the worker took to build the database, ms. */
  buildMs: number;
}

export type SearchRequest =
  | {
      type: 'search/setLibrary';
      id: number;
      /**
       * Every clip's body transforms back to back (layout.ts BODY_FRAME_STRIDE floats a frame).
       * Sent once, as a transferred ArrayBuffer or a SharedArrayBuffer; the worker keeps its own
       * resampled copy, so the page may reuse a shared buffer afterwards.
       */
      bodies: Float32Array;
      clips: SearchClipHeader[];
      character: CharacterDefinition;
      options?: Partial<DatabaseOptions>;
    }
  | { type: 'search/query'; id: number; query: SearchQuery; options?: Partial<SearchOptions> };

export type SearchReply =
  | { type: 'search/ready'; id: number; info: SearchLibraryInfo }
  | { type: 'search/result'; id: number; result: SearchResult; ms: number }
  | { type: 'search/error'; id: number; message: string };
