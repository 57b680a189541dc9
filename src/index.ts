/**
 * Burst: physically based hit reactions for motion-capture characters (Zordan, Majkowska, Chiu and
 * Fast, "Dynamic Response for Motion Capture Animation", SIGGRAPH 2005), for games and tools.
 *
 * Units: metres, seconds, radians (degrees only in Scenario.facingDeg). Frames: Y up,
 * right-handed, as three.js. Poses, velocities and body transforms use the layouts of
 * core/character/layout.ts. Node-only helpers (reading library files) are in node.ts.
 */
import type { PhysicsSource } from './core/physics/index.ts';
import { createLocalResponder } from './core/response/local.ts';
import { HUMANOID } from './core/character/humanoid.ts';
import type { Responder, ResponderConfig } from './core/response/responder.ts';
import { createWorkerResponder } from './workers/responder.ts';
import { asBurstError } from './core/errors.ts';
import { checkProportions } from './core/response/proportions.ts';

export * from './core/character/layout.ts';
export type { BodyDefinition, BodyShape, CharacterDefinition, Vec3 } from './core/character/types.ts';
export { HUMANOID, HUMANOID_STANDING_ROOT_HEIGHT } from './core/character/humanoid.ts';
export type { Clip, MotionLibrary } from './core/motion/clip.ts';
export * from './core/motion/index.ts';
export type {
  CostBreakdown, HandBack, ImpulseScenario, MatchCandidate, Quality, ResponseResult, Scenario, Segment, SpliceQuality, Timings, Track,
} from './core/response/types.ts';
export type { MatchFilter } from './core/response/clip-filter.ts';
export type { SearchOptions } from './core/search/query.ts';
export { BurstError, asBurstError, type BurstErrorCode } from './core/errors.ts';
export { SEGMENT, FELL_PELVIS_HEIGHT } from './core/response/types.ts';
export { DEFAULT_RESPONSE_OPTIONS, type ResponseOptions } from './core/response/pipeline.ts';
export { Responder, type ResponderConfig, type RespondOptions } from './core/response/responder.ts';
export { summarizeResult } from './core/response/summary.ts';
export { writeResultBvh } from './core/response/export.ts';
export { loadPhysics, Physics, World, Character } from './core/physics/index.ts';

// Written inline so that a bundler ships the module next to the library.
const WASM_URL = new URL('../wasm/dist/burst_physics.wasm', import.meta.url);

export interface CreateResponderOptions extends ResponderConfig {
  /**
   * 'workers' (the default in a page): physics and search in two Web Workers; 'in-process' (the
   * default in Node and in workers): both in the calling thread.
   */
  mode?: 'workers' | 'in-process';
  /** Where the physics module is, for in-process mode (default: the file shipped with Burst). */
  physics?: PhysicsSource;
}

/**
 * Creates a responder. Its respond(scenario) and respondToImpulse(hit) return Promises of a
 * ResponseResult; free() MUST be called when it is no longer needed (it ends its workers and
 * frees its wasm memory).
 */
export function createResponder(options: CreateResponderOptions): Responder {
  const inPage = typeof window !== 'undefined' && typeof document !== 'undefined' && typeof Worker !== 'undefined';
  const mode = options.mode ?? (inPage ? 'workers' : 'in-process');
  try {
    // A character of its own must fit the library's clips (proportions.ts); Burst's own does by construction.
    const clips = (options?.library as { clips?: unknown } | undefined)?.clips;
    const wellFormed = Array.isArray(clips) && clips.every((c) => c !== null && typeof c === 'object' && (c as { poses?: unknown }).poses instanceof Float32Array);
    if (options?.character !== undefined && options.character !== HUMANOID && wellFormed) checkProportions(options.character, options.library);
    if (mode === 'workers') return createWorkerResponder(options);
    return createLocalResponder({ ...options, physicsSource: options.physics ?? WASM_URL });
  } catch (e) {
    throw asBurstError(e);
  }
}
