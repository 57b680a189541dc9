/**
 * The messages of Burst's workers, in both directions, as discriminated unions on `type`. Every
 * request carries an id chosen by the sender; every reply answers one id, with the result or an
 * error message (the thrown Error's message, unchanged).
 *
 * Sections: the physics worker (physics.worker.ts), the search worker (search.worker.ts).
 */
import type { CharacterDefinition } from '../core/character/types.ts';
import type { HeadRef } from '../core/response/options.ts';
import type { PassRecord, PassSpec } from '../core/response/passes.ts';

// ---------------------------------------------------------------------------------------------
// Physics worker: whole simulation passes (core/response/passes.ts); records come back transferred.
// ---------------------------------------------------------------------------------------------

export type PhysicsRequest =
  | { type: 'init'; id: number; character: CharacterDefinition }
  /** `from`: a kept head's id (pass-head.ts), or none. */
  | { type: 'run'; id: number; spec: PassSpec; from?: HeadRef | null }
  /** Runs and keeps a pass's first `ticks` control ticks; answered by 'kept'. */
  | { type: 'head'; id: number; spec: PassSpec; ticks: number };

export type PhysicsReply =
  | { type: 'ready'; id: number }
  | { type: 'ran'; id: number; record: PassRecord }
  | { type: 'kept'; id: number; head: HeadRef }
  | { type: 'error'; id: number; message: string };

// ---------------------------------------------------------------------------------------------
// Search worker: its messages live with the search (core/search/messages.ts), which speaks them.
// ---------------------------------------------------------------------------------------------

export type { SearchClipHeader, SearchLibraryInfo, SearchReply, SearchRequest } from '../core/search/messages.ts';
