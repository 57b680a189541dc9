/**
 * A game's hit: the recipient's own state and an impulse on one of its bodies, with no attacker.
 * The burst starts at once (there is no kinematic contact check); the result's frames start at the
 * impact, so every frame is the transition or the found clip after it.
 */
import { POSE_STRIDE, VEL_STRIDE } from '../character/layout.ts';
import { DEFAULT_RESPONSE_OPTIONS, finishRecipient, resolveClip, runBurst, simulationPasses, type ResponseContext, type ResponseExtras } from './pipeline.ts';
import { headingOf, placementFor } from './placement.ts';
import { RECORD_RATE } from './passes.ts';
import { trackPose, type Track } from './scene.ts';
import { comDistance, PUSH_CHECK_TIME } from './match-choice.ts';
import { keepAboveGround, moveAwayForPush } from './assemble.ts';
import { computeBodyTransforms } from '../motion/fk.ts';
import { clipDuration, samplePose } from '../motion/sample.ts';
import type { ImpulseScenario, ResponseResult } from './types.ts';
import type { Clip } from '../motion/clip.ts';
import { measureResponseQuality } from './quality.ts';
import { validateResponseOptions } from './validate-options.ts';
import { handBackOf } from './handback.ts';

const E = 'Burst.Respond: impulse';

/** A game's hit is pushed away from a point this far behind it, against the impulse, metres (computeImpulseResponse). */
export const PUSH_ORIGIN_DISTANCE = 100;

function checkVector(name: string, v: unknown, n: number): void {
  if (!Array.isArray(v) || v.length !== n || !v.every((x) => typeof x === 'number' && Number.isFinite(x))) {
    throw new Error(`${E}: ${name}: expected ${n} finite numbers, got ${JSON.stringify(v)}`);
  }
}

/** A game's hit's previous motion: its clip playing on from recipientTime, placed where the game's character is now. */
export function previousMotion(clip: Clip, s: Pick<ImpulseScenario, 'pose' | 'recipientTime'>): Track {
  const at = new Float32Array(POSE_STRIDE);
  samplePose(clip, s.recipientTime, at);
  const placement = placementFor(at[0]!, at[2]!, headingOf(at, 3), s.pose[0]!, s.pose[2]!, headingOf(s.pose, 3));
  return { clip, start: s.recipientTime, speed: 1, placement };
}

/**
 * Computes the response to a game's hit; `onLead`, if given, hears the result's first frames
 * (the reaction delay's, simulation 2's own: burst.ts leadFrames) as soon as simulation 2's head
 * has them, before the search is done.
 */
export async function computeImpulseResponse(
  ctx: ResponseContext, s: ImpulseScenario, extras?: ResponseExtras, onLead?: (poses: Float32Array) => void,
): Promise<ResponseResult> {
  const t0 = performance.now();
  validateResponseOptions(ctx.options);
  const o = { ...DEFAULT_RESPONSE_OPTIONS, ...ctx.options, search: { ...DEFAULT_RESPONSE_OPTIONS.search, ...ctx.options?.search } };
  const prevClip = resolveClip(ctx.library, s.recipientClip, 'recipientClip');
  const prevDuration = clipDuration(prevClip);
  if (typeof s.recipientTime !== 'number' || !Number.isFinite(s.recipientTime) || s.recipientTime < 0 || s.recipientTime > prevDuration + 1e-9) {
    throw new Error(`${E}: recipientTime: expected a time in "${prevClip.name}" from 0 to ${prevDuration.toFixed(3)} s, got ${String(s.recipientTime)}`);
  }
  if (!(s.pose instanceof Float32Array) || s.pose.length !== POSE_STRIDE) throw new Error(`${E}: pose: expected a Float32Array of ${POSE_STRIDE} numbers`);
  if (!(s.velocity instanceof Float32Array) || s.velocity.length !== VEL_STRIDE) throw new Error(`${E}: velocity: expected a Float32Array of ${VEL_STRIDE} numbers`);
  for (let i = 0; i < POSE_STRIDE; i++) if (!Number.isFinite(s.pose[i]!)) throw new Error(`${E}: pose[${i}]: expected a finite number, got ${s.pose[i]}`);
  for (let i = 0; i < VEL_STRIDE; i++) if (!Number.isFinite(s.velocity[i]!)) throw new Error(`${E}: velocity[${i}]: expected a finite number, got ${s.velocity[i]}`);
  if (!Number.isInteger(s.body) || s.body < 0 || s.body >= ctx.character.bodies.length) {
    throw new Error(`${E}: body: expected a body index 0 to ${ctx.character.bodies.length - 1}, got ${s.body}`);
  }
  checkVector('point', s.point, 3);
  checkVector('impulse', s.impulse, 3);
  const delay = s.delay ?? 0.15;
  const friction = s.friction ?? 0.5;
  if (!(delay >= 0 && delay <= 0.5)) throw new Error(`${E}: delay: expected 0 to 0.5 s, got ${delay}`);
  if (!(friction >= 0 && friction <= 5)) throw new Error(`${E}: friction: expected 0 to 5, got ${friction}`);

  const previous = previousMotion(prevClip, s);
  // The match must not carry the body back against the blow: measured along the impulse's
  // horizontal direction, as the distance from a point PUSH_ORIGIN_DISTANCE behind the hit (from
  // so far, a distance is the displacement along the impulse). From a point 1 m behind, as from an
  // attacker standing there, a runner struck from the side was asked to end farther from it than
  // the no-hit run, which carries it 1.8 m on: the found clip was moved up to 80 cm for that.
  const ih = Math.hypot(s.impulse[0], s.impulse[2]);
  const from: [number, number] = ih > 1e-9
    ? [s.point[0] - (PUSH_ORIGIN_DISTANCE * s.impulse[0]) / ih, s.point[2] - (PUSH_ORIGIN_DISTANCE * s.impulse[2]) / ih]
    : [s.pose[0]!, s.pose[2]!];
  const ahead = new Float32Array(POSE_STRIDE);
  trackPose(previous, PUSH_CHECK_TIME, ahead);
  const b = await runBurst(ctx, o, {
    constraints: ih > 1e-9 ? { attackerStart: 0, from, noHitDistance: comDistance(ctx.character, ahead, from[0], from[1]) } : undefined,
    recipient: { pose: s.pose, vel: s.velocity },
    previous,
    previousStart: 0,
    delay,
    friction,
    impulse: { body: s.body, point: s.point, impulse: s.impulse },
    onLead,
  });
  if (b.constraints) Object.assign(b, moveAwayForPush(ctx.character, o, b, null, 0, b.constraints));
  const out = finishRecipient(ctx.character, o, b, new Float32Array(0));
  // Out of the ground (captured clips dip up to 17 cm in places), the lead's frames as they are.
  keepAboveGround(ctx.character, out.poses, undefined, b.lead + 1);
  computeBodyTransforms(ctx.character, out.poses, out.frameCount, out.bodies);
  const { tA, tB, tC, tD, headMs } = b.times;
  const tE = performance.now();
  return {
    contact: true,
    scenario: {
      attackerClip: '',
      recipientClip: s.recipientClip,
      facingDeg: NaN,
      delay,
      friction,
      distance: NaN,
      lateral: NaN,
      strength: NaN,
      attackerStart: NaN,
      recipientStart: s.recipientTime,
      recipientHold: false,
      attackerRootAtImpact: [NaN, NaN, NaN],
      recipientRootAtImpact: [s.pose[0]!, s.pose[1]!, s.pose[2]!],
    },
    fps: RECORD_RATE,
    frameCount: out.frameCount,
    impactTime: 0,
    recipient: { poses: out.poses, segment: out.segment },
    attacker: { poses: new Float32Array(0) },
    match: {
      clip: b.m.clipName, clipTime: b.m.clipTime, handoverTime: b.m.handoverTime, alignment: b.m.alignment, distance: b.m.distance, breakdown: b.m.breakdown,
      alternatives: b.found.alternatives.map((m) => ({ clip: m.clipName, clipTime: m.clipTime, handoverTime: m.handoverTime, alignment: m.alignment, distance: m.distance, breakdown: m.breakdown })),
    },
    transition: { start: 0, end: b.T },
    blow: null,
    trajectories: out.trajectories,
    timings: { sim1Ms: tB - tA, searchMs: tC - tB - headMs, sim2Ms: tD - tC + headMs, blendMs: tE - tD, totalMs: tE - t0, physicsSteps: { one: b.steps.one, two: b.steps.two, besideSearch: { ...b.steps.besideSearch } } },
    quality: measureResponseQuality(ctx.character, { recipientPoses: out.poses, fps: RECORD_RATE, t0: 0, t1: b.K, delay, recipientBodies: out.bodies }),
    laterHits: [],
    warnings: b.warnings,
    handBack: handBackOf(b, 0, out.poses, RECORD_RATE),
    // both passes start at the hit (frame 0)
    ...(extras?.simulations ? { simulations: simulationPasses(b, 0) } : {}),
  };
}
