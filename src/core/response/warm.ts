/**
 * The warm-up responses that Responder.ready() runs once, computed and thrown away, so that the
 * physics module, the search and the pipeline's own code have each run once (the engines compile
 * them at their first run: the first response of a page took 2.5 s where the second took 0.8): a
 * small impulse on the first clip of the library, and two strike scenes that land (warmUpStrikes).
 * Their results are not kept, and a response does not depend on the ones before it.
 */
import { BODY_STRIDE, BODY_FRAME_STRIDE, POSE_STRIDE, VEL_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import type { MotionLibrary } from '../motion/clip.ts';
import { computeBodyTransforms } from '../motion/fk.ts';
import { samplePose, samplePoseVelocity } from '../motion/sample.ts';
import { findStrike } from './strike.ts';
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

/**
 * Real contact for the strike paths: the library's clip with the fastest hand or foot (its strike
 * as strike.ts findStrike finds it; on the shipped library the mirrored run's foot) against the
 * first other clip, held, from the front and from the side, the scene placed as for any strike.
 * One small scene left the first real strike after ready() 1.5 to 1.9 times the cost of the second
 * (bench/ready.bench.ts): the engines compile a function for speed only after it has run many
 * times, and a glancing touch runs little of the contact, the search's bounds and the blend. Empty
 * for a library without two clips of 3 frames or more.
 */
export function warmUpStrikes(library: MotionLibrary): Scenario[] {
  const usable = library.clips.filter((c) => c.frameCount >= 3);
  if (usable.length < 2) return [];
  let attacker = usable[0]!, fastest = -1;
  for (const c of usable) {
    const v = findStrike(c, 0).peakSpeed;
    if (v > fastest) {
      fastest = v;
      attacker = c;
    }
  }
  const recipient = usable.find((c) => c !== attacker)!;
  return [0, 90].map((facingDeg) => ({ attackerClip: attacker.name, recipientClip: recipient.name, recipientHold: true, facingDeg }));
}
