/**
 * The dynamic response (paper sections 4 and 5): the kinematic scene and its strike (scene.ts,
 * strike.ts), the rewind to the last frame before the swept first contact (contact.ts), one burst
 * of simulation 1, search, simulation 2 and final blend (burst.ts), the attacker's return to its
 * clip and the tracks' assembly (assemble.ts), and later hits, each a burst of its own. The physics
 * and the search are services, so the same pipeline runs with workers in the page and in-process
 * in Node.
 */
import { POSE_STRIDE, VEL_STRIDE } from '../character/layout.ts';
import { poseVelocity } from '../motion/sample.ts';
import type { SearchMatch } from '../search/search.ts';
import { afterFramesOf, blendAttackerInto, finishRecipient, keepAboveGround, moveAwayForPush, nextContact, stageTimes } from './assemble.ts';
import { pushAttackerClear } from './clearance.ts';
import { runBurst, type Burst } from './burst.ts';
import { comDistance, PUSH_CHECK_TIME, type MatchConstraints } from './match-choice.ts';
import { DEFAULT_RESPONSE_OPTIONS, resolveClip, resolveScenario, type ResponseContext, type ResponseOptions } from './options.ts';
import { RECORD_RATE } from './passes.ts';
import { placeSceneApart, trackDuration, trackPose, trackPoses, trackVelocity, type Track } from './scene.ts';
import { measureResponseQuality } from './quality.ts';
import { SEGMENT, type MatchCandidate, type ResponseResult, type Scenario } from './types.ts';
import { validateResponseOptions } from './validate-options.ts';
import { handBackOf } from './handback.ts';

export { DEFAULT_RESPONSE_OPTIONS, resolveClip, resolveScenario } from './options.ts';
export type { PhysicsService, ResponseContext, ResponseOptions, SearchService } from './options.ts';
export { runBurst, type Burst, type BurstStart } from './burst.ts';
export { finishRecipient } from './assemble.ts';

const now = () => (typeof performance !== 'undefined' ? performance.now() : Date.now());

function toCandidate(m: SearchMatch): MatchCandidate {
  return { clip: m.clipName, clipTime: m.clipTime, handoverTime: m.handoverTime, alignment: m.alignment, distance: m.distance, breakdown: m.breakdown };
}

/**
 * What a burst's match must respect (match-choice.ts MatchConstraints): the attacker's clip from
 * `attackerStart`, its root where it stands at the burst's start (`attackerPose` at offset `ao`),
 * and the no-hit motion (`noHit` from scene time `t`) PUSH_CHECK_TIME later.
 */
function pushConstraints(
  def: ResponseContext['character'], attacker: Track, attackerStart: number, attackerPose: Float32Array, ao: number, noHit: Track, t: number,
): MatchConstraints {
  const from: [number, number] = [attackerPose[ao]!, attackerPose[ao + 2]!];
  const pose = new Float32Array(POSE_STRIDE);
  trackPose(noHit, t + PUSH_CHECK_TIME, pose);
  return { attacker, attackerStart, from, noHitDistance: comDistance(def, pose, from[0], from[1]) };
}

function stateOf(tr: Track, t: number): { pose: Float32Array; vel: Float32Array } {
  const pose = new Float32Array(POSE_STRIDE);
  const vel = new Float32Array(VEL_STRIDE);
  trackPose(tr, t, pose);
  trackVelocity(tr, t, vel);
  return { pose, vel };
}

interface LaterBurst {
  burst: Burst;
  start: number;
  /** Its first frame in the tracks. */
  frame: number;
}

/**
 * The recipient's and the attacker's frames before the impact (frames 0 to the burst's start, at
 * `fps`), as they are before the tracks are assembled: computeResponse's `onBefore` gets them
 * before simulation 1 starts (the responder's streaming, stream.ts). Read them; do not keep them.
 */
export interface BeforeFrames {
  fps: number;
  recipient: Float32Array;
  attacker: Float32Array;
}

/** What a caller asks computeResponse to add to the result (none of it changes the response). */
export interface ResponseExtras {
  /** Add ResponseResult.simulations: the recipient's poses in the first burst's simulations 1 and 2. */
  simulations?: boolean;
}

/**
 * Computes the response to a scenario; `onBefore`, if given, hears the frames before the impact
 * first; `extras` asks for more in the result (ResponseExtras).
 */
export async function computeResponse(
  ctx: ResponseContext, scenario: Scenario, onBefore?: (frames: BeforeFrames) => void, extras?: ResponseExtras,
): Promise<ResponseResult> {
  const t0 = now();
  validateResponseOptions(ctx.options);
  const o: ResponseOptions = { ...DEFAULT_RESPONSE_OPTIONS, ...ctx.options, search: { ...DEFAULT_RESPONSE_OPTIONS.search, ...ctx.options?.search } };
  const def = ctx.character;
  const s = resolveScenario(ctx.library, scenario);
  const aClip = resolveClip(ctx.library, s.attackerClip, 'attackerClip');
  const rClip = resolveClip(ctx.library, s.recipientClip, 'recipientClip');
  const placed = placeSceneApart(def, aClip, rClip, {
    facing: (s.facingDeg * Math.PI) / 180,
    distance: s.distance,
    attackerStart: s.attackerStart,
    recipientStart: s.recipientStart,
    recipientHold: s.recipientHold,
  });
  const { scene, contact } = placed;
  const fps = RECORD_RATE;
  const resolvedBase = { ...s, attackerStart: placed.attackerStart, recipientStart: placed.recipientStart, distance: scene.distance, lateral: scene.lateral };

  if (contact === null) {
    // Nothing touches: both clips play through.
    const n = Math.max(2, Math.round(trackDuration(scene.attacker) * fps) + 1);
    const rp = trackPoses(scene.recipient, 0, fps, n);
    const ap = trackPoses(scene.attacker, 0, fps, n);
    return {
      contact: false,
      scenario: { ...resolvedBase, attackerRootAtImpact: [NaN, NaN, NaN], recipientRootAtImpact: [NaN, NaN, NaN] },
      fps,
      frameCount: n,
      impactTime: -1,
      recipient: { poses: rp, segment: new Uint8Array(n).fill(SEGMENT.Before) },
      attacker: { poses: ap },
      match: null,
      transition: null,
      blow: null,
      trajectories: null,
      timings: { sim1Ms: 0, searchMs: 0, sim2Ms: 0, blendMs: 0, totalMs: now() - t0, physicsSteps: { one: 0, two: 0, besideSearch: { one: 0, two: 0 } } },
      quality: null,
      laterHits: [],
      warnings: [...placed.warnings],
      handBack: null,
      ...(extras?.simulations ? { simulations: null } : {}),
    };
  }

  // Rewind: the simulation starts at the last display frame before the first contact.
  const ts = contact.startTime;
  const rState = stateOf(scene.recipient, ts);
  const aState = stateOf(scene.attacker, ts);
  const strikeAt = Math.max(0, scene.strikeTime - ts);
  const strike = { strikeBody: scene.strike.body, strength: s.strength };
  const nBefore = Math.round(ts * fps);
  const before = trackPoses(scene.recipient, 0, fps, nBefore);
  onBefore?.({ fps, recipient: before, attacker: trackPoses(scene.attacker, 0, fps, nBefore) });
  const b = await runBurst(ctx, o, {
    constraints: pushConstraints(def, scene.attacker, ts, aState.pose, 0, scene.recipient, ts),
    recipient: rState,
    previous: scene.recipient,
    previousStart: ts,
    delay: s.delay,
    friction: s.friction,
    attacker: { state: aState, track: scene.attacker, start: ts, strikeAt, ...strike },
  });
  const { K, T, m, rec2, found } = b;

  // Assemble both tracks at the display rate: before, transition, after.
  let ap = trackPoses(scene.attacker, 0, fps, nBefore + K + 1 + afterFramesOf(o, b));
  blendAttackerInto(o, ap, rec2, nBefore, K, Math.round(strikeAt * fps));
  Object.assign(b, moveAwayForPush(def, o, b, ap, nBefore, b.constraints));
  const out = finishRecipient(def, o, b, before);

  // Later hits (a one-two punch, which the paper could not handle): each starts a new burst from
  // the current state.
  let rp = out.poses, seg = out.segment;
  const later: LaterBurst[] = [];
  const warnings = [...placed.warnings, ...b.warnings];
  let from = nBefore + Math.round((rec2.contactEnd + o.nextHitGap) * fps);
  while (later.length + 1 < o.maxBursts) {
    const k = nextContact(def, rp, ap, from, Math.min(rp.length / POSE_STRIDE, Math.floor(trackDuration(scene.attacker) * fps)), o.nextHitSpeed);
    if (k < 0) break;
    const t2 = k / fps;
    const prevBurst = later.length ? later[later.length - 1]!.burst : b;
    const prevStart = later.length ? later[later.length - 1]!.start : ts;
    const state = (poses: Float32Array) => {
      const pose = poses.slice(k * POSE_STRIDE, (k + 1) * POSE_STRIDE);
      const vel = new Float32Array(VEL_STRIDE);
      const k0 = Math.max(0, k - 1), k1 = Math.min(poses.length / POSE_STRIDE - 1, k + 1);
      poseVelocity(poses, k0 * POSE_STRIDE, poses, k1 * POSE_STRIDE, (k1 - k0) / fps, vel);
      return { pose, vel };
    };
    const r2 = state(rp);
    // The previous motion: the clip the last burst was heading for, where it stands at t2.
    const previous: Track = {
      clip: prevBurst.mClip,
      start: Math.max(0, prevBurst.m.clipTime - prevBurst.T + (t2 - prevStart)),
      speed: 1,
      placement: prevBurst.placement,
    };
    const bn = await runBurst(ctx, o, {
      constraints: pushConstraints(def, scene.attacker, t2, ap, k * POSE_STRIDE, previous, 0),
      recipient: r2, previous, previousStart: 0, delay: s.delay, friction: s.friction,
      attacker: { state: state(ap), track: scene.attacker, start: t2, strikeAt: 0, ...strike },
    });
    const apN = trackPoses(scene.attacker, 0, fps, k + bn.K + 1 + afterFramesOf(o, bn));
    apN.set(ap.subarray(0, Math.min(ap.length, k * POSE_STRIDE)), 0);
    blendAttackerInto(o, apN, bn.rec2, k, bn.K);
    Object.assign(bn, moveAwayForPush(def, o, bn, apN, k, bn.constraints));
    const outN = finishRecipient(def, o, bn, rp.slice(0, k * POSE_STRIDE));
    outN.segment.set(seg.subarray(0, k), 0);
    rp = outN.poses;
    seg = outN.segment;
    ap = apN;
    warnings.push(...bn.warnings);
    later.push({ burst: bn, start: t2, frame: k });
    from = k + Math.round((bn.rec2.contactEnd + o.nextHitGap) * fps);
  }
  // Both tracks the same length, and out of the ground.
  const nAll = rp.length / POSE_STRIDE;
  if (ap.length / POSE_STRIDE !== nAll) {
    const apAll = trackPoses(scene.attacker, 0, fps, nAll);
    apAll.set(ap.subarray(0, Math.min(ap.length, apAll.length)));
    ap = apAll;
  }
  keepAboveGround(def, rp);
  keepAboveGround(def, ap);
  // The attacker stopped by the body it hit, on the final frames (keepAboveGround's lifts move bodies too).
  pushAttackerClear(def, o, ap, rp, nBefore);
  // The quality figures, from the frames as they are returned.
  const quality = (at: number, K: number) =>
    measureResponseQuality(def, { recipientPoses: rp, attackerPoses: ap, fps, t0: at, t1: Math.min(nAll - 1, at + K), delay: s.delay });
  const tE = now();
  return {
    contact: true,
    scenario: {
      ...resolvedBase,
      attackerRootAtImpact: [aState.pose[0]!, aState.pose[1]!, aState.pose[2]!],
      recipientRootAtImpact: [rState.pose[0]!, rState.pose[1]!, rState.pose[2]!],
    },
    fps,
    frameCount: nAll,
    impactTime: ts,
    recipient: { poses: rp, segment: seg },
    attacker: { poses: ap },
    match: { ...toCandidate(m), alternatives: [found.best, ...found.alternatives].filter((x) => x !== m).map(toCandidate) },
    transition: { start: ts, end: ts + T },
    blow: { impulse: [...b.rec1.blowImpulse], contactTime: rec2.contactEnd },
    trajectories: out.trajectories,
    timings: stageTimes(t0, tE, [b, ...later.map((l) => l.burst)]),
    quality: quality(nBefore, K),
    laterHits: later.map((l) => ({
      impactTime: l.start,
      match: { ...toCandidate(l.burst.m), alternatives: [l.burst.found.best, ...l.burst.found.alternatives].filter((x) => x !== l.burst.m).map(toCandidate) },
      transition: { start: l.start, end: l.start + l.burst.T },
      quality: quality(l.frame, l.burst.K),
    })),
    warnings,
    handBack: later.length ? handBackOf(later[later.length - 1]!.burst, later[later.length - 1]!.frame, rp, fps) : handBackOf(b, nBefore, rp, fps),
    ...(extras?.simulations ? { simulations: simulationPasses(b, nBefore) } : {}),
  };
}

/**
 * A burst's two passes for ResponseResult.simulations, both from result frame `fromFrame` (its
 * impact): copies, since the passes' own arrays stay the burst's and a placed result moves its
 * frames in place.
 */
export function simulationPasses(b: Burst, fromFrame: number): NonNullable<ResponseResult['simulations']> {
  return {
    sim1: { fromFrame, frameCount: b.frames1, poses: b.rec1.recipientPoses.slice(0, b.frames1 * POSE_STRIDE) },
    sim2: { fromFrame, frameCount: b.K + 1, poses: b.rec2.recipientPoses.slice(0, (b.K + 1) * POSE_STRIDE) },
  };
}
