/**
 * Burst: physically based hit reactions for motion-capture characters (Zordan, Majkowska, Chiu and
 * Fast, "Dynamic Response for Motion Capture Animation", SIGGRAPH 2005), for games and tools.
 *
 * This entry is what a game needs: the responder and its results, the layout that reads a result's
 * frames, the motion library (fetch, parse, merge, import BVH) and writing a result out. The rest
 * (the physics module itself, forward kinematics helpers, quaternion arithmetic, BVH and DeepMimic
 * import internals, the library file's format constants) is in 'burst/advanced' (advanced.ts);
 * Node-only helpers (reading library files) are in 'burst/node' (node.ts). tests/unit/public-api.test.ts
 * holds the list of this entry's names: a change to it is deliberate.
 *
 * Units: metres, seconds, radians (degrees only in Scenario.facingDeg). Frames: Y up,
 * right-handed, as three.js. Poses, velocities and body transforms use the layouts of
 * core/character/layout.ts.
 */
import type { PhysicsSource } from './core/physics/index.ts';
import { createLocalResponder } from './core/response/local.ts';
import { HUMANOID } from './core/character/humanoid.ts';
import type { Responder, ResponderConfig } from './core/response/responder.ts';
import { createWorkerResponder } from './workers/responder.ts';
import { asBurstError } from './core/errors.ts';
import { checkProportions } from './core/response/proportions.ts';

// The responder and its results.
export { Responder, type ResponderConfig, type RespondOptions } from './core/response/responder.ts';
export type { FramesChunk, FramesListener } from './core/response/stream.ts';
export type {
  CostBreakdown, HandBack, ImpulseScenario, MatchCandidate, Quality, ResponseResult, Scenario, Segment, SpliceQuality, Timings, Track,
} from './core/response/types.ts';
export { SEGMENT } from './core/response/types.ts';
export type { MatchFilter } from './core/response/clip-filter.ts';
export type { SearchOptions } from './core/search/query.ts';
export { DEFAULT_RESPONSE_OPTIONS, type ResponseOptions } from './core/response/pipeline.ts';
export { BurstError, asBurstError, type BurstErrorCode } from './core/errors.ts';
export type { PhysicsSource } from './core/physics/index.ts';

// The character and the layout of a result's frames.
export { HUMANOID } from './core/character/humanoid.ts';
export type { BodyDefinition, BodyShape, CharacterDefinition, Vec3 } from './core/character/types.ts';
export {
  BODY_NAMES, JOINT_NAMES, POSE_STRIDE, POSE_ROOT_POS, POSE_ROOT_ROT, POSE_JOINT_ROT, VEL_STRIDE, BODY_STRIDE, BODY_FRAME_STRIDE,
  type BodyName, type JointName,
} from './core/character/layout.ts';
export { computeBodyTransforms } from './core/motion/fk.ts';
export { samplePose } from './core/motion/sample.ts';

// The motion library: fetch, parse, merge; your own BVH clips.
export type { Clip, MotionLibrary } from './core/motion/clip.ts';
export { fetchLibrary } from './core/motion/shipped.ts';
export { parseLibrary, mergeLibraries, type ParseOptions } from './core/motion/library-file.ts';
export { parseBvh, type Bvh, type BvhJoint } from './core/motion/bvh-parse.ts';
export { retargetBvh, type BvhUnits, type RetargetOptions } from './core/motion/bvh-retarget.ts';
export type { BvhMap } from './core/motion/bvh-maps.ts';

// A result, out.
export { summarizeResult } from './core/response/summary.ts';
export { writeResultBvh } from './core/response/export.ts';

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
