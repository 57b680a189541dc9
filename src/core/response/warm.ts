/**
 * The warm-up responses that Responder.ready() runs once, computed and thrown away, so that the
 * physics module, the search and the pipeline's own code have each run once (the engines compile
 * them at their first run: the first response of a page took 2.5 s where the second took 0.8): a
 * small impulse on the first clip of the library, and that clip walking into itself (a strike
 * scene, with an attacker, when the two touch). Their results are not kept, and a response does
 * not depend on the ones before it.
 */
import { BODY_STRIDE, BODY_FRAME_STRIDE, POSE_STRIDE, VEL_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import type { MotionLibrary } from '../motion/clip.ts';
import { computeBodyTransforms } from '../motion/fk.ts';
import { samplePose, samplePoseVelocity } from '../motion/sample.ts';
import type { ImpulseScenario, Scenario } from './types.ts';

/** A push on the chest of the library's first clip, 1/3 s into it; null for a library too short to use. */
export function warmUpScenario(library: MotionLibrary, def: CharacterDefinition): ImpulseScenario | null {
  const clip = library.clips[0];
  if (!clip || clip.frameCount < 3) return null;
  const t = Math.min(1 / 3, (clip.frameCount - 1) / clip.fps / 2);
  const pose = new Float32Array(POSE_STRIDE), velocity = new Float32Array(VEL_STRIDE);
  samplePose(clip, t, pose);
  samplePoseVelocity(clip, t, velocity);
  const bodies = new Float32Array(BODY_FRAME_STRIDE);
  computeBodyTransforms(def, pose, 1, bodies);
  const c = 2 * BODY_STRIDE;
  return {
    pose, velocity, recipientClip: clip.name, recipientTime: t,
    body: 2, point: [bodies[c]!, bodies[c + 1]! + 0.1, bodies[c + 2]!], impulse: [0, 0, -40],
  };
}

/** The first clip against itself, face to face 0.6 m apart, for the strike paths. */
export function warmUpStrike(library: MotionLibrary): Scenario | null {
  const clip = library.clips[0];
  return clip && clip.frameCount >= 3 ? { attackerClip: clip.name, recipientClip: clip.name, facingDeg: 0, distance: 0.6 } : null;
}
