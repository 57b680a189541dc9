/**
 * The choice among the search's best match and its alternatives (burst.ts): each one placed where
 * the final blend will put it and charged for what the final frames would have to do for it.
 */
import { BODY_FRAME_STRIDE, POSE_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import { centreOfMass, computeBodyTransforms } from '../motion/fk.ts';
import { clipDuration, samplePose } from '../motion/sample.ts';
import type { SearchMatch } from '../search/search.ts';
import { easeInOut } from './blend.ts';
import { ATTACKER_PUSH_TENT, pushAttacker } from './clearance.ts';
import { resolveClip, type ResponseContext, type ResponseOptions } from './options.ts';
import { RECORD_RATE } from './passes.ts';
import { clipPlacement, placePose } from './placement.ts';
import { frameLowestY } from './quality.ts';
import { trackPoses, type Track } from './scene.ts';
import { STANDS_ON_GROUND } from './swing.ts';

const _pa = new Float32Array(POSE_STRIDE);
const _pr = new Float32Array(POSE_STRIDE);
const _bb = new Float32Array(BODY_FRAME_STRIDE);
const _c = [0, 0, 0];

/** Seconds after the impact at which a response must have carried the body away from the attacker. */
export const PUSH_CHECK_TIME = 0.5;

/** Horizontal distance (metres) of a pose's centre of mass from (x, z). */
export function comDistance(def: CharacterDefinition, pose: Float32Array, x: number, z: number, o = 0): number {
  computeBodyTransforms(def, pose.subarray(o, o + POSE_STRIDE), 1, _bb);
  centreOfMass(def, _bb, _c);
  return Math.hypot(_c[0]! - x, _c[2]! - z);
}

/** What a match must respect: the attacker's clip (not to walk into) and the no-hit motion (not to come back against the blow). */
export interface MatchConstraints {
  /** The attacker's clip from attackerStart (none for a game's own hit). */
  attacker?: Track;
  attackerStart: number;
  /** The attacker's root at the impact (x, z) and the no-hit motion's centre-of-mass distance from it PUSH_CHECK_TIME after the impact. */
  from: [number, number];
  noHitDistance: number;
}

/** What a metre of a match's miss (below) adds to its search distance in chooseMatch. */
export const MISS_COST = 20;
/** The rate at which chooseMatch checks a match's frames after its hand-over, Hz. */
const CHOICE_RATE = 30;
/**
 * chooseMatch's allowances, metres and seconds: the found clip's centre of mass may stand
 * HEIGHT_TOLERANCE above or below simulation 1's at the hand-over, and rise RISE_TOLERANCE within
 * RISE_TIME after it. Measured on the shared library: the captured dodges rise 0.17-0.22 m out of
 * their duck within 0.6 s, a backflip's take-off 0.39 m.
 */
export const HEIGHT_TOLERANCE = 0.05;
/** A match may hold the body this far above the ground where simulation 1 stands on it (swing.ts STANDS_ON_GROUND), metres (the quality audit's floating rule). */
export const FLOAT_TOLERANCE = 0.03;
export const RISE_TOLERANCE = 0.25;
export const RISE_TIME = 0.6;

/**
 * Of the search's best match and its alternatives, the one of least search distance plus
 * MISS_COST per metre of its miss, each placed where the final blend will put it: its centre of
 * mass on simulation 1's at its hand-over (clipPlacement; simulation 2 follows simulation 1's
 * centre of mass closely over a transition). The miss is what the final frames would have to do
 * for the match: (1) how far the attacker would be pushed back to stay out of the match's frames
 * after the hand-over (pushAttacker, the same push the final frames get, at CHOICE_RATE over
 * afterTime), with what overlap a push of MAX_ATTACKER_PUSH leaves, plus (2) how far short the
 * match's centre of mass falls, PUSH_CHECK_TIME after the impact, of the distance from the
 * attacker it must keep (noHitDistance), plus (3) how far its centre of mass at the hand-over
 * stands above or below simulation 1's, (3b) how far the clip frames leading into the match, which
 * simulation 2's controller tracks after the delay, sink below simulation 1's, (4) how far it
 * then rises, beyond the allowances above, and (5) how high the clip frames leading into it hold
 * the body off the ground where simulation 1 stands on it, beyond FLOAT_TOLERANCE. A match that
 * walks through the attacker, into the blow, down into a crouch the physics never made, up into a
 * jump, or down from one (a jump's landing: the blend's swing feet follow the clip's up to 20 cm off
 * the floor) pays for it; a match that stays on its feet where it was struck
 * pays only for stopping the attacker's follow-through, not for the whole lunge the attacker's
 * clip carries on with (a light punch from the side: 0.29 m for a backward dodge, where charging
 * the lunge in full made a get-up's crouch the cheapest).
 */
export function chooseMatch(
  def: CharacterDefinition, ctx: ResponseContext, candidates: SearchMatch[], k: MatchConstraints, o: ResponseOptions, sim1: { poses: Float32Array; bodies: Float32Array; frames: number },
  delay: number,
): SearchMatch {
  const fps = RECORD_RATE;
  let choice = candidates[0]!, least = Infinity;
  for (const c of candidates) {
    if (c.distance >= least) continue;
    const clip = resolveClip(ctx.library, c.clipName, 'match');
    const K = Math.min(sim1.frames - 1, Math.max(1, Math.round(c.handoverTime * fps)));
    samplePose(clip, c.clipTime, _pa);
    const pl = clipPlacement(def, _pa, sim1.poses, sim1.bodies, K);
    let miss = 0;
    // (3) The blend spreads the root's error at the hand-over over the transition: a clip whose
    // centre of mass stands far above or below simulation 1's is a rise or a drop the physics
    // never made (a light punch blended into a get-up's crouch bobs 19 cm down and up in 0.2 s).
    computeBodyTransforms(def, _pa, 1, _bb);
    centreOfMass(def, _bb, _c);
    const cy = _c[1]!;
    centreOfMass(def, sim1.bodies, _c, K * BODY_FRAME_STRIDE);
    miss += Math.max(0, Math.abs(cy - _c[1]!) - HEIGHT_TOLERANCE);
    // (3b) Simulation 2's controller tracks the clip's frames that lead into the match, from the
    // delay on, its weight easing to 1 at the hand-over (desired.ts): a match whose lead-in lies
    // low (the end of a get-up, whose earlier frames are on the floor) drives a body the blow left
    // standing down into a crouch (a 30 N s kick in the side: the pelvis 0.87 -> 0.37 m in 0.8 s).
    // (5) Where simulation 1 stands on the ground, a clip with both feet in the air (a jump's
    // flight, a dance's or a spin's hop) holds the body up off a floor the physics stands on: the
    // blend lifts feet that it drags to the clip's whole swing, so the clip's height counts in full
    // (weighted by the blend's weight, a jump's landing that floated 20 cm was charged 4 cm). Read
    // from the same lead-in frames, before the hand-over.
    const T = K / fps;
    let sag = 0, float = 0;
    for (let t = delay; t <= T + 1e-9; t += 1 / CHOICE_RATE) {
      samplePose(clip, Math.max(0, c.clipTime - T + t), _pr);
      computeBodyTransforms(def, _pr, 1, _bb);
      centreOfMass(def, _bb, _c);
      const lead = _c[1]!;
      const j = Math.min(K, Math.round(t * fps));
      centreOfMass(def, sim1.bodies, _c, j * BODY_FRAME_STRIDE);
      sag = Math.max(sag, easeInOut((t - delay) / Math.max(1e-9, T - delay)) * (_c[1]! - lead));
      if (t < T - 1e-9 && frameLowestY(def, sim1.bodies, j * BODY_FRAME_STRIDE) < STANDS_ON_GROUND) float = Math.max(float, frameLowestY(def, _bb, 0));
    }
    miss += Math.max(0, sag - HEIGHT_TOLERANCE);
    miss += Math.max(0, float - FLOAT_TOLERANCE);
    // (4) A struck body does not jump: the clip's centre of mass rising more than RISE_TOLERANCE
    // within RISE_TIME of the hand-over (a backflip's take-off, 0.39 m) is energy the blow never gave.
    let rise = 0;
    for (let t = 1 / CHOICE_RATE; t <= RISE_TIME + 1e-9 && c.clipTime + t <= clipDuration(clip); t += 1 / CHOICE_RATE) {
      samplePose(clip, c.clipTime + t, _pr);
      computeBodyTransforms(def, _pr, 1, _bb);
      centreOfMass(def, _bb, _c);
      rise = Math.max(rise, _c[1]! - cy);
    }
    miss += Math.max(0, rise - RISE_TOLERANCE);
    if (c.handoverTime < PUSH_CHECK_TIME) {
      samplePose(clip, Math.min(clipDuration(clip), c.clipTime + PUSH_CHECK_TIME - c.handoverTime), _pa);
      placePose(pl, _pa);
      computeBodyTransforms(def, _pa, 1, _bb);
      centreOfMass(def, _bb, _c);
      miss += Math.max(0, k.noHitDistance - Math.hypot(_c[0]! - k.from[0], _c[2]! - k.from[1]));
    }
    if (k.attacker && c.distance + MISS_COST * miss < least) {
      const n = Math.floor(Math.min(o.afterTime, clipDuration(clip) - c.clipTime) * CHOICE_RATE + 1e-9) + 1;
      const rp = new Float32Array(n * POSE_STRIDE);
      for (let f = 0; f < n; f++) {
        samplePose(clip, c.clipTime + f / CHOICE_RATE, rp, f * POSE_STRIDE);
        placePose(pl, rp, f * POSE_STRIDE);
      }
      const ap = trackPoses(k.attacker, k.attackerStart + c.handoverTime, CHOICE_RATE, n);
      const push = pushAttacker(def, o, ap, rp, 0, Math.round((ATTACKER_PUSH_TENT * CHOICE_RATE) / RECORD_RATE));
      miss += push.largest + push.left;
    }
    const score = c.distance + MISS_COST * miss;
    if (score < least) {
      least = score;
      choice = c;
    }
  }
  return choice;
}
