/**
 * Assembling a response's tracks from its bursts: the recipient's before, transition and after
 * parts; the attacker's return to its clip; the found clip moved away for the push; both tracks
 * kept out of the ground; and the later hits' search. (The attacker pushed back out of the
 * recipient: clearance.ts.)
 */
import { BODY_FRAME_STRIDE, BODY_STRIDE, POSE_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import { computeBodyTransforms } from '../motion/fk.ts';
import { quatSlerp } from '../motion/quat.ts';
import { clipDuration, samplePose } from '../motion/sample.ts';
import { blendAttacker } from './blend.ts';
import { blendOnto, type Burst } from './burst.ts';
import { comDistance, PUSH_CHECK_TIME } from './match-choice.ts';
import { sweptFirstContact, type BodySource } from './contact.ts';
import type { ResponseOptions } from './options.ts';
import { RECORD_RATE, type PassRecord } from './passes.ts';
import { placePose } from './placement.ts';
import { frameLowestY } from './quality.ts';
import { STRIKING_BODIES } from './strike.ts';
import { SEGMENT, type Timings } from './types.ts';
import { clearanceClock } from './clearance.ts';
import { SWING_LIFT_RATE } from './swing.ts';

/** The attacker after a burst at frame `at`: its simulation for a few frames, then back to its clip. */
export function blendAttackerInto(o: ResponseOptions, ap: Float32Array, rec2: PassRecord, at: number, K: number, strikeFrame = 0): void {
  const fps = RECORD_RATE;
  const follow = Math.min(strikeFrame + Math.round(o.attackerFollowTime * fps), K);
  const back = Math.max(1, Math.min(Math.round(o.attackerBlendTime * fps), K - follow));
  const aSim = rec2.attackerPoses.subarray(0, (K + 1) * POSE_STRIDE);
  const aClipPart = ap.slice(at * POSE_STRIDE, (at + K + 1) * POSE_STRIDE);
  // Where the attacker's simulation has no frame (it diverged, or left the world), its clip stands in.
  for (let i = 0; i < aSim.length; i += POSE_STRIDE) {
    if (!Number.isFinite(aSim[i]!)) aSim.set(aClipPart.subarray(i, i + POSE_STRIDE), i);
  }
  const aOut = new Float32Array((K + 1) * POSE_STRIDE);
  blendAttacker(aSim, aClipPart, K + 1, follow, back, aOut);
  ap.set(aOut, at * POSE_STRIDE);
}

/** Body transforms of a frame-major pose track at time t (seconds, frames at fps), poses interpolated. */
export function poseTrackSource(def: CharacterDefinition, poses: Float32Array, fps: number): BodySource {
  const n = poses.length / POSE_STRIDE;
  const pose = new Float32Array(POSE_STRIDE);
  return (t, out) => {
    const x = Math.min(n - 1, Math.max(0, t * fps));
    const i = Math.min(n - 2, Math.floor(x)), u = x - i;
    const a = i * POSE_STRIDE, b = (i + 1) * POSE_STRIDE;
    for (let c = 0; c < 3; c++) pose[c] = (1 - u) * poses[a + c]! + u * poses[b + c]!;
    for (let q = 3; q < POSE_STRIDE; q += 4) quatSlerp(poses, a + q, poses, b + q, u, pose, q);
    computeBodyTransforms(def, pose, 1, out);
  };
}

/**
 * The first frame in [from, until) at which a strike lands (checked at 30 Hz, swept between): the
 * attacker's hand or foot touches the recipient moving faster than minSpeed (m/s), so that a body
 * merely resting against the other is no new hit. Returns the display frame before the contact
 * (where the new burst starts), or -1.
 */
export function nextContact(def: CharacterDefinition, rp: Float32Array, ap: Float32Array, from: number, until: number, minSpeed: number): number {
  if (until - from < 2) return -1;
  const fps = RECORD_RATE;
  const a = poseTrackSource(def, ap, fps), r = poseTrackSource(def, rp, fps);
  const before = new Float64Array(BODY_FRAME_STRIDE), after = new Float64Array(BODY_FRAME_STRIDE);
  const c = sweptFirstContact(def, a, r, from / fps, (until - 1) / fps, (hit, t) => {
    if (!STRIKING_BODIES.includes(hit.attackerBody)) return false;
    const h = 1 / 120;
    a(t - h, before);
    a(t + h, after);
    const o = hit.attackerBody * BODY_STRIDE;
    return Math.hypot(after[o]! - before[o]!, after[o + 1]! - before[o + 1]!, after[o + 2]! - before[o + 2]!) / (2 * h) >= minSpeed;
  });
  return c ? Math.max(from, Math.floor(c.freeTime * fps + 1e-6)) : -1;
}

/**
 * The found clip moved away from the attacker for the push: when PUSH_CHECK_TIME after the impact
 * the response's centre of mass is nearer the attacker than the no-hit motion's by more than
 * `push` allows, the placement is moved away from the attacker (from its root at the hand-over, or
 * the push's origin without one, toward the found clip's root), 2 cm at a time up to maxMove,
 * until it is not; the blend spreads the move over the transition. It no longer moves for the
 * attacker's frames: a found clip that comes into them is charged in the choice of the match
 * (match-choice.ts chooseMatch), and what overlap is left pushes the attacker back (clearance.ts pushAttackerClear),
 * as moving the found clip 66 cm for a 4 cm overlap slid the body at 4 m/s.
 * Returns the placement used and the frames (clip frames and transition) for it.
 */
export function moveAwayForPush(
  def: CharacterDefinition, o: ResponseOptions, b: Burst, ap: Float32Array | null, at: number,
  push?: { from: [number, number]; noHitDistance: number },
): Pick<Burst, 'placement' | 'clipFrames' | 'transition' | 'feet'> & { moved: number } {
  const t0 = performance.now();
  try {
    return moveForPush(def, o, b, ap, at, push);
  } finally {
    clearanceClock.ms += performance.now() - t0;
    clearanceClock.calls++;
  }
}


function moveForPush(
  def: CharacterDefinition, o: ResponseOptions, b: Burst, ap: Float32Array | null, at: number,
  push?: { from: [number, number]; noHitDistance: number },
): Pick<Burst, 'placement' | 'clipFrames' | 'transition' | 'feet'> & { moved: number } {
  const { K, m, mClip, rec2 } = b;
  const best = { placement: b.placement, clipFrames: b.clipFrames, transition: b.transition, feet: b.feet, moved: 0 };
  if (!push) return best;
  const fps = RECORD_RATE;
  const pushFrame = Math.round(PUSH_CHECK_TIME * fps);
  const pose = new Float32Array(POSE_STRIDE);
  // Away: from the attacker's root at the hand-over (or the push's origin) toward the found clip's root.
  samplePose(mClip, m.clipTime, pose);
  placePose(b.placement, pose);
  const ak = (at + K) * POSE_STRIDE;
  const ox = ap && ak < ap.length ? ap[ak]! : push.from[0], oz = ap && ak < ap.length ? ap[ak + 2]! : push.from[1];
  let dx = pose[0]! - ox, dz = pose[2]! - oz;
  const len = Math.hypot(dx, dz) || 1;
  dx /= len;
  dz /= len;
  const shortfall = (p: Float32Array) => Math.max(0, push.noHitDistance - comDistance(def, p, push.from[0], push.from[1]));
  if (pushFrame > K) {
    // The push is measured on a frame of the found clip, which a move shifts as a whole.
    samplePose(mClip, Math.min(clipDuration(mClip), m.clipTime + (pushFrame - K) / fps), pose);
    placePose(b.placement, pose);
    let s = 0;
    while (s + 0.02 <= o.maxMove + 1e-9 && shortfall(pose) > 0) {
      s += 0.02;
      pose[0]! += dx * 0.02;
      pose[2]! += dz * 0.02;
    }
    if (s === 0) return best;
    const pl = { yaw: b.placement.yaw, x: b.placement.x + dx * s, z: b.placement.z + dz * s };
    return { placement: pl, ...blendOnto(def, rec2.recipientPoses, mClip, m.clipTime, K, pl, b.blendHold, b.lead), moved: s };
  }
  // The push is measured inside the transition: each move is blended again.
  pose.set(b.transition.subarray(pushFrame * POSE_STRIDE, (pushFrame + 1) * POSE_STRIDE));
  let least = shortfall(pose);
  if (least === 0) return best;
  let out = best;
  for (let s = 0.02; s <= o.maxMove + 1e-9 && least > 0; s += 0.02) {
    const pl = { yaw: b.placement.yaw, x: b.placement.x + dx * s, z: b.placement.z + dz * s };
    const f = blendOnto(def, rec2.recipientPoses, mClip, m.clipTime, K, pl, b.blendHold, b.lead);
    pose.set(f.transition.subarray(pushFrame * POSE_STRIDE, (pushFrame + 1) * POSE_STRIDE));
    const miss = shortfall(pose);
    if (miss < least) {
      least = miss;
      out = { placement: pl, ...f, moved: s };
    }
  }
  return out;
}

/** keepAboveGround's tent lifts a frame whose bodies are all above the floor at most this high, metres (under the quality audit's 3 cm of floating). */
export const LIFT_HOVER = 0.025;

/**
 * Raises, in place, the root of every frame of a track whose bodies go below the ground (captured
 * clips dip up to 8 cm in places; the blend computes no collisions), by a smooth envelope of the
 * sinking: a tent of `reach` frames either side of each frame's sinking, so the lift itself moves
 * no faster than sink / reach frames, except that a frame which does not sink rises only until its
 * lowest point is LIFT_HOVER above the floor (the tent lifted a body already on its feet beside a
 * dip 3-4 cm into the air). The frames that do not sink nearby are untouched, and so are frames
 * 0 to fixed - 1 (a game's hit's lead, burst.ts leadFrames), from which the lift then rises at most
 * SWING_LIFT_RATE a frame.
 */
export function keepAboveGround(def: CharacterDefinition, poses: Float32Array, reach = 8, fixed = 0): void {
  const n = poses.length / POSE_STRIDE;
  const bodies = new Float32Array(n * BODY_FRAME_STRIDE);
  computeBodyTransforms(def, poses, n, bodies);
  const low = new Float64Array(n);
  let any = false;
  for (let k = fixed; k < n; k++) {
    low[k] = frameLowestY(def, bodies, k * BODY_FRAME_STRIDE);
    if (low[k]! < 0) any = true;
  }
  if (!any) return;
  for (let k = fixed; k < n; k++) {
    let lift = 0;
    for (let j = Math.max(0, k - reach); j <= Math.min(n - 1, k + reach); j++) {
      if (low[j]! < 0) lift = Math.max(lift, -low[j]! * (1 - Math.abs(j - k) / (reach + 1)));
    }
    // The tent lifts a frame that does not sink no higher than LIFT_HOVER above the floor; after
    // the fixed frames, by at most SWING_LIFT_RATE a frame from them.
    if (fixed > 0) lift = Math.min(lift, SWING_LIFT_RATE * (k - fixed + 1));
    poses[k * POSE_STRIDE + 1]! += Math.min(lift, Math.max(-low[k]!, LIFT_HOVER - low[k]!, 0));
  }
}

/**
 * The recipient's whole track from a burst: `before` (mocap up to the burst, nBefore frames), the
 * transition, then the found clip for up to afterTime; with its segments and plots.
 */
export function finishRecipient(def: CharacterDefinition, o: ResponseOptions, b: Burst, before: Float32Array) {
  const fps = RECORD_RATE;
  const { K, m, mClip, rec1, rec2, frames1, placement, transition } = b;
  const nBefore = before.length / POSE_STRIDE;
  const afterFrames = afterFramesOf(o, b);
  const n = nBefore + K + 1 + afterFrames;
  const rp = new Float32Array(n * POSE_STRIDE);
  const seg = new Uint8Array(n);
  rp.set(before, 0);
  rp.set(transition, nBefore * POSE_STRIDE);
  seg.fill(SEGMENT.Transition, nBefore, nBefore + K + 1);
  for (let k = 1; k <= afterFrames; k++) {
    const o2 = (nBefore + K + k) * POSE_STRIDE;
    samplePose(mClip, m.clipTime + k / fps, rp, o2);
    placePose(placement, rp, o2);
  }
  seg.fill(SEGMENT.After, nBefore + K + 1);

  const bodies = new Float32Array(n * BODY_FRAME_STRIDE);
  computeBodyTransforms(def, rp, n, bodies);
  const waist = (src: Float32Array, frames: number, from = 0) => {
    const w = new Float32Array(frames);
    for (let k = 0; k < frames; k++) w[k] = src[(from + k) * BODY_FRAME_STRIDE + BODY_STRIDE + 1]!;
    return w;
  };
  const times = new Float32Array(frames1);
  for (let k = 0; k < frames1; k++) times[k] = k / fps;
  return {
    frameCount: n,
    poses: rp,
    segment: seg,
    bodies,
    trajectories: {
      times,
      sim1WaistY: waist(rec1.recipientBodies, frames1),
      sim2WaistY: waist(rec2.recipientBodies, K + 1),
      blendWaistY: waist(bodies, K + 1, nBefore),
      sim2TorqueNorm: rec2.torqueNorm,
    },
  };
}

/** How many frames of the found clip play after a burst's transition. */
export function afterFramesOf(o: ResponseOptions, b: Burst): number {
  return Math.max(0, Math.min(Math.round(o.afterTime * RECORD_RATE), Math.floor((clipDuration(b.mClip) - b.m.clipTime) * RECORD_RATE)));
}

/**
 * Stage times of a response, ms, summed over its bursts: the two passes and the search; blendMs is
 * the rest (scene, blends, assembly, figures).
 */
export function stageTimes(t0: number, tEnd: number, bursts: Burst[]): Timings {
  let sim1Ms = 0, searchMs = 0, sim2Ms = 0;
  const physicsSteps = { one: 0, two: 0, besideSearch: { one: 0, two: 0 } };
  for (const b of bursts) {
    sim1Ms += b.times.tB - b.times.tA;
    // Simulation 2's head ran (in-process) or was sent (to the physics worker) in the search's span.
    searchMs += b.times.tC - b.times.tB - b.times.headMs;
    sim2Ms += b.times.tD - b.times.tC + b.times.headMs;
    physicsSteps.one += b.steps.one;
    physicsSteps.two += b.steps.two;
    physicsSteps.besideSearch.one += b.steps.besideSearch.one;
    physicsSteps.besideSearch.two += b.steps.besideSearch.two;
  }
  const totalMs = tEnd - t0;
  return { sim1Ms, searchMs, sim2Ms, blendMs: totalMs - sim1Ms - searchMs - sim2Ms, totalMs, physicsSteps };
}
