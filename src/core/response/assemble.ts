/**
 * Assembling a response's tracks from its bursts: the recipient's before, transition and after
 * parts; the attacker's return to its clip; the found clip moved out of the attacker where its
 * placement would walk through it; both tracks kept out of the ground; and the later hits' search.
 */
import { BODY_COUNT, BODY_FRAME_STRIDE, BODY_STRIDE, POSE_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import { centreOfMass, computeBodyTransforms } from '../motion/fk.ts';
import { quatSlerp } from '../motion/quat.ts';
import { clipDuration, samplePose } from '../motion/sample.ts';
import { blendAttacker } from './blend.ts';
import { blendOnto, comDistance, PUSH_CHECK_TIME, type Burst } from './burst.ts';
import { sweptFirstContact, type BodySource } from './contact.ts';
import type { ResponseOptions } from './options.ts';
import { RECORD_RATE, type PassRecord } from './passes.ts';
import { placePose } from './placement.ts';
import { capsuleProxies, deepestOverlap, worldSegments } from './proxies.ts';
import { frameLowestY } from './quality.ts';
import { STRIKING_BODIES } from './strike.ts';
import { SEGMENT, type Timings } from './types.ts';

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
 * The found clip moved out of the attacker: when the recipient's transition and after frames
 * (from `placement`) come into the attacker's frames `ap` (from frame `at`) by more than
 * maxCharacterOverlap, or when PUSH_CHECK_TIME after the impact its centre of mass is nearer the
 * attacker than the no-hit motion's (`push`), the placement is moved away from the attacker, 2 cm
 * at a time up to maxMove, until neither holds; the blend spreads the move over the transition.
 * Returns the placement used and the frames (clip frames and transition) for it.
 */
export function moveClearOfAttacker(
  def: CharacterDefinition, o: ResponseOptions, b: Burst, ap: Float32Array | null, at: number, afterFrames: number,
  push?: { from: [number, number]; noHitDistance: number },
): Pick<Burst, 'placement' | 'clipFrames' | 'transition' | 'feet'> & { moved: number } {
  const t0 = performance.now();
  try {
    return moveClear(def, o, b, ap, at, afterFrames, push);
  } finally {
    clearanceClock.ms += performance.now() - t0;
    clearanceClock.calls++;
  }
}

/**
 * Wall time spent in moveClearOfAttacker since the module loaded, ms, and its calls: the respond
 * bench's stage breakdown reads it (the pipeline's own Timings count it in blendMs).
 */
export const clearanceClock = { ms: 0, calls: 0 };

function moveClear(
  def: CharacterDefinition, o: ResponseOptions, b: Burst, ap: Float32Array | null, at: number, afterFrames: number,
  push?: { from: [number, number]; noHitDistance: number },
): Pick<Burst, 'placement' | 'clipFrames' | 'transition' | 'feet'> & { moved: number } {
  const { K, m, mClip, rec2 } = b;
  const fps = RECORD_RATE;
  const proxies = capsuleProxies(def);
  const n = ap ? Math.min(ap.length / POSE_STRIDE - at, K + 1 + afterFrames) : Math.min(K + 1 + afterFrames, Math.round(PUSH_CHECK_TIME * fps) + 1);
  const aSeg = new Float64Array(n * 6 * BODY_COUNT);
  const bodies = new Float32Array(BODY_FRAME_STRIDE);
  for (let k = 0; ap && k < n; k++) {
    computeBodyTransforms(def, ap.subarray((at + k) * POSE_STRIDE, (at + k + 1) * POSE_STRIDE), 1, bodies);
    worldSegments(proxies, bodies, 0, aSeg.subarray(k * 6 * BODY_COUNT));
  }
  const rSeg = new Float64Array(6 * BODY_COUNT);
  const pose = new Float32Array(POSE_STRIDE);
  // Away: from the attacker's root at the hand-over (or the push's origin) toward the found clip's root.
  const ak = Math.min(n - 1, K) * POSE_STRIDE + at * POSE_STRIDE;
  samplePose(mClip, m.clipTime, pose);
  placePose(b.placement, pose);
  const ox = ap ? ap[ak]! : push?.from[0] ?? pose[0]!, oz = ap ? ap[ak + 2]! : push?.from[1] ?? pose[2]!;
  let dx = pose[0]! - ox, dz = pose[2]! - oz;
  const len = Math.hypot(dx, dz) || 1;
  dx /= len;
  dz /= len;
  const pushFrame = Math.round(PUSH_CHECK_TIME * fps);
  const stride = 6 * BODY_COUNT;
  // The after frames move with the placement as a whole: their proxies and centres of mass are
  // computed once, and a move only offsets them.
  const after = Math.max(0, n - (K + 1));
  const afterSeg = new Float64Array(after * stride);
  const afterCom = new Float64Array(after * 2);
  const c = [0, 0, 0];
  for (let i = 0; i < after; i++) {
    samplePose(mClip, m.clipTime + (i + 1) / fps, pose);
    placePose(b.placement, pose);
    computeBodyTransforms(def, pose, 1, bodies);
    worldSegments(proxies, bodies, 0, afterSeg.subarray(i * stride));
    centreOfMass(def, bodies, c);
    afterCom[2 * i] = c[0]!;
    afterCom[2 * i + 1] = c[2]!;
  }
  const moved = new Float64Array(stride);
  const shortfallAt = (x: number, z: number) => (push ? Math.max(0, push.noHitDistance - Math.hypot(x - push.from[0], z - push.from[1])) : 0);
  // Only an overlap beyond the allowance counts, so the overlap tests seek no shallower one
  // (deepestOverlap's floor).
  // A miss is needed exactly only when it could be the least so far: given a `cap`, a sum stops as
  // soon as `base` plus the part summed reaches it (both terms only grow, and so does the sum when
  // rounded), and returns that part, which is enough to tell the caller it is no better.
  /** How far a move of s metres leaves the after frames from the rules: overlap beyond the allowance plus the push's shortfall. */
  const afterMiss = (s: number, cap = Infinity): number => {
    let worst = -Infinity, shortfall = 0;
    for (let i = 0; i < after; i++) {
      const k = K + 1 + i;
      if (k === pushFrame) shortfall = shortfallAt(afterCom[2 * i]! + dx * s, afterCom[2 * i + 1]! + dz * s);
      if (!ap) continue;
      for (let e = 0; e < stride; e += 3) {
        moved[e] = afterSeg[i * stride + e]! + dx * s;
        moved[e + 1] = afterSeg[i * stride + e + 1]!;
        moved[e + 2] = afterSeg[i * stride + e + 2]! + dz * s;
      }
      worst = Math.max(worst, deepestOverlap(proxies, aSeg.subarray(k * stride, (k + 1) * stride), moved, 0xffff, o.maxCharacterOverlap).depth);
      const part = Math.max(0, worst - o.maxCharacterOverlap) + shortfall;
      if (part >= cap) return part;
    }
    return Math.max(0, worst - o.maxCharacterOverlap) + shortfall;
  };
  /** The same for the transition's frames, which a move re-blends. */
  const transitionMiss = (transition: Float32Array, base = 0, cap = Infinity): number => {
    let worst = -Infinity, shortfall = 0;
    for (let k = 0; k <= K && k < n; k++) {
      pose.set(transition.subarray(k * POSE_STRIDE, (k + 1) * POSE_STRIDE));
      if (push && k === pushFrame) shortfall = Math.max(0, push.noHitDistance - comDistance(def, pose, push.from[0], push.from[1]));
      if (!ap) continue;
      computeBodyTransforms(def, pose, 1, bodies);
      worldSegments(proxies, bodies, 0, rSeg);
      worst = Math.max(worst, deepestOverlap(proxies, aSeg.subarray(k * stride, (k + 1) * stride), rSeg, 0xffff, o.maxCharacterOverlap).depth);
      const part = Math.max(0, worst - o.maxCharacterOverlap) + shortfall;
      if (base + part >= cap) return part;
    }
    return Math.max(0, worst - o.maxCharacterOverlap) + shortfall;
  };
  let best = { placement: b.placement, clipFrames: b.clipFrames, transition: b.transition, feet: b.feet, moved: 0 };
  let bestMiss = afterMiss(0) + transitionMiss(b.transition);
  if (bestMiss === 0) return best;
  // The smallest move that clears the after frames (cheap), then onward while the re-blended
  // transition still misses.
  let s = 0.02, leastAfter = Infinity, sLeast = 0.02;
  for (let t = 0.02; t <= o.maxMove + 1e-9; t += 0.02) {
    const miss = afterMiss(t, leastAfter);
    if (miss < leastAfter) {
      leastAfter = miss; sLeast = t;
    }
    if (miss === 0) break;
  }
  s = sLeast;
  for (; bestMiss > 0 && s <= o.maxMove + 1e-9; s += 0.02) {
    const afterPart = afterMiss(s, bestMiss);
    if (afterPart >= bestMiss) continue; // no better, whatever the blend
    const pl = { yaw: b.placement.yaw, x: b.placement.x + dx * s, z: b.placement.z + dz * s };
    const f = blendOnto(def, rec2.recipientPoses, mClip, m.clipTime, K, pl, b.blendHold);
    const miss = afterPart + transitionMiss(f.transition, afterPart, bestMiss);
    if (miss < bestMiss) {
      bestMiss = miss;
      best = { placement: pl, ...f, moved: s };
    }
  }
  return best;
}

/**
 * The transition kept out of the attacker: the blend computes no collisions, and pulling the
 * recipient toward the found clip can push an arm into a foot that simulation 2 had just touched.
 * Where a transition frame comes into the attacker's frame (`ap` from frame `at`) by more than
 * maxCharacterOverlap, its joints are turned back toward simulation 2's own frame (which respected
 * the contact), as little as does, found by bisection; the root stays (moving it back would make
 * it jump). The caller then limits the rotation speeds this gives. The first and last frames are not changed.
 * Returns how many frames it moved.
 */
export function yieldToAttacker(def: CharacterDefinition, o: ResponseOptions, b: Burst, ap: Float32Array, at: number): number {
  const { K, transition } = b;
  const sim = b.rec2.recipientPoses;
  const proxies = capsuleProxies(def);
  const bodies = new Float32Array(BODY_FRAME_STRIDE);
  const aSeg = new Float64Array(6 * BODY_COUNT), rSeg = new Float64Array(6 * BODY_COUNT);
  const pose = new Float32Array(POSE_STRIDE), blended = new Float32Array(POSE_STRIDE);
  const overlap = (p: Float32Array) => {
    computeBodyTransforms(def, p, 1, bodies);
    worldSegments(proxies, bodies, 0, rSeg);
    return deepestOverlap(proxies, aSeg, rSeg).depth;
  };
  const mix = (k: number, u: number) => {
    const so = k * POSE_STRIDE;
    // The root stays where the blend put it (moving it back would make it jump); the joints turn back.
    for (let c = 0; c < 7; c++) pose[c] = blended[c]!;
    for (let q = 7; q < POSE_STRIDE; q += 4) quatSlerp(sim, so + q, blended, q, u, pose, q);
  };
  let moved = 0;
  for (let k = 1; k < K && at + k < ap.length / POSE_STRIDE; k++) {
    computeBodyTransforms(def, ap.subarray((at + k) * POSE_STRIDE, (at + k + 1) * POSE_STRIDE), 1, bodies);
    worldSegments(proxies, bodies, 0, aSeg);
    blended.set(transition.subarray(k * POSE_STRIDE, (k + 1) * POSE_STRIDE));
    if (overlap(blended) <= o.maxCharacterOverlap) continue;
    let lo = 0, hi = 1;
    for (let i = 0; i < 12; i++) {
      const u = (lo + hi) / 2;
      mix(k, u);
      if (overlap(pose) <= o.maxCharacterOverlap) lo = u;
      else hi = u;
    }
    mix(k, lo);
    transition.set(pose, k * POSE_STRIDE);
    moved++;
  }
  return moved;
}

/**
 * Raises, in place, the root of every frame of a track whose bodies go below the ground (captured
 * clips dip up to 8 cm in places; the blend computes no collisions), by a smooth envelope of the
 * sinking: a tent of `reach` frames either side of each frame's sinking, so the lift itself moves
 * no faster than sink / reach frames. The frames that do not sink nearby are untouched.
 */
export function keepAboveGround(def: CharacterDefinition, poses: Float32Array, reach = 8): void {
  const n = poses.length / POSE_STRIDE;
  const bodies = new Float32Array(n * BODY_FRAME_STRIDE);
  computeBodyTransforms(def, poses, n, bodies);
  const sink = new Float64Array(n);
  let any = false;
  for (let k = 0; k < n; k++) {
    sink[k] = Math.max(0, -frameLowestY(def, bodies, k * BODY_FRAME_STRIDE));
    if (sink[k]! > 0) any = true;
  }
  if (!any) return;
  for (let k = 0; k < n; k++) {
    let lift = 0;
    for (let j = Math.max(0, k - reach); j <= Math.min(n - 1, k + reach); j++) {
      if (sink[j]! > 0) lift = Math.max(lift, sink[j]! * (1 - Math.abs(j - k) / (reach + 1)));
    }
    poses[k * POSE_STRIDE + 1]! += lift;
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
  for (const b of bursts) {
    sim1Ms += b.times.tB - b.times.tA;
    searchMs += b.times.tC - b.times.tB;
    sim2Ms += b.times.tD - b.times.tC;
  }
  const totalMs = tEnd - t0;
  return { sim1Ms, searchMs, sim2Ms, blendMs: totalMs - sim1Ms - searchMs - sim2Ms, totalMs };
}
