/**
 * The messages of Burst's workers, in both directions, as discriminated unions on `type`. Every
 * request carries an id chosen by the sender; every reply answers one id, with the result or an
 * error message (the thrown Error's message, unchanged).
 *
 * Sections: the physics worker (physics.worker.ts), the search worker (search.worker.ts).
 */
import type { CharacterDefinition } from '../core/character/types.ts';
import type { PassRecord, PassSpec } from '../core/response/passes.ts';
import type { DatabaseOptions } from '../core/search/database.ts';
import type { SearchOptions, SearchQuery } from '../core/search/query.ts';
import type { SearchResult } from '../core/search/search.ts';

// ---------------------------------------------------------------------------------------------
// Physics worker: whole simulation passes (core/response/passes.ts); records come back transferred.
// ---------------------------------------------------------------------------------------------

export type PhysicsRequest =
  | { type: 'init'; id: number; character: CharacterDefinition }
  | { type: 'run'; id: number; spec: PassSpec };

export type PhysicsReply =
  | { type: 'ready'; id: number }
  | { type: 'ran'; id: number; record: PassRecord }
  | { type: 'error'; id: number; message: string };

// ---------------------------------------------------------------------------------------------
// Search worker
// ---------------------------------------------------------------------------------------------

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
