/**
 * The dynamic response (paper sections 4 and 5): the kinematic scene, the rewind to the last
 * frame before contact, simulation 1, the search, simulation 2, the final blend and the attacker's
 * return to its clip. The physics and the search are services, so the same pipeline runs with
 * workers in the page and in-process in Node.
 */
import { BODY_FRAME_STRIDE, BODY_STRIDE, JOINT_COUNT, POSE_ROOT_ROT, POSE_STRIDE, VEL_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import type { Clip, MotionLibrary } from '../motion/clip.ts';
import { centreOfMass, computeBodyTransforms } from '../motion/fk.ts';
import { clipDuration, poseVelocity, samplePose } from '../motion/sample.ts';
import type { SearchOptions, SearchQuery } from '../search/query.ts';
import type { SearchMatch, SearchResult } from '../search/search.ts';
import { blendAttacker, blendTransition } from './blend.ts';
import { desiredRotations } from './desired.ts';
import { CONTROL_RATE, jointTargetsOf, RECORD_RATE, TICKS_PER_FRAME, type PassCharacter, type PassRecord, type PassSpec } from './passes.ts';
import { headingOf, placementFor, placePose, type Placement } from './placement.ts';
import { frameLowestY, measureQuality } from './quality.ts';
import { capsuleProxies, deepestOverlap, worldSegments } from './proxies.ts';
import { CONTACT_CHECK_RATE, STRIKING_BODIES, placeSceneApart, trackDuration, trackPose, trackPoses, trackVelocity, type Track } from './scene.ts';
import { SEGMENT, type MatchCandidate, type ResponseResult, type Scenario, type Timings } from './types.ts';

export interface PhysicsService {
  run(spec: PassSpec): Promise<PassRecord>;
}
export interface SearchService {
  query(q: SearchQuery, options?: Partial<SearchOptions>): Promise<SearchResult>;
}

/** Tuning of the response; every field has a documented default (DEFAULT_RESPONSE_OPTIONS). */
export interface ResponseOptions {
  /** Simulation 2's PD gains (paper: one hand-picked pair for the whole transition): kp s^-2, kv s^-1. */
  kp: number;
  kv: number;
  /** Simulation 1's weak hold of the impact pose, as a factor on kp and kv. */
  holdScale: number;
  /**
   * A factor on the hip, knee and ankle gains: the legs carry the body's weight, but the
   * inertia-scaled servo scales their torque by the small inertia of what lies below them.
   */
  legGainScale: number;
  /** The attacker's tracking gains and its root servo (natural frequency rad/s, damping ratio). */
  attackerKp: number;
  attackerKv: number;
  attackerRootOmega: number;
  attackerRootZeta: number;
  /** How long the attacker stays simulated after the impact, seconds. */
  attackerSimTime: number;
  /** In simulation 1 the attacker leaves this long after the characters last touched, seconds. */
  attackerLeaveAfterContact: number;
  /**
   * Simulation 1 steps at twice the small step from this long after the last contact (seconds;
   * Infinity: never). The paper needs the small step for good contact, not for the tail.
   */
  coarseAfter: number;
  /** The attacker follows its simulation for this long after the impact, then blends back over attackerBlendTime. */
  attackerFollowTime: number;
  attackerBlendTime: number;
  /** How much of the found clip plays after the transition, seconds (at most the clip's rest). */
  afterTime: number;
  /** Ground friction of simulation 1 (the paper's 1.0). */
  sim1Friction: number;
  /** Options passed to the search (hand-over range, weights, alternatives). */
  search: Partial<SearchOptions>;
  /** At most this many bursts in one response: later hits each start a new one (1: the paper's single burst). */
  maxBursts: number;
  /** A new contact counts as another hit only this long after the last burst's contact ended, seconds. */
  nextHitGap: number;
  /** ... and only if the attacker's hand or foot arrives faster than this, m/s. */
  nextHitSpeed: number;
}

export const DEFAULT_RESPONSE_OPTIONS: ResponseOptions = {
  kp: 600,
  kv: 50,
  holdScale: 0.5,
  legGainScale: 5,
  attackerKp: 1500,
  attackerKv: 80,
  attackerRootOmega: 15,
  attackerRootZeta: 1,
  attackerSimTime: 0.5,
  attackerLeaveAfterContact: 0.05,
  coarseAfter: 0.1,
  attackerFollowTime: 4 / 30,
  attackerBlendTime: 0.25,
  afterTime: 2,
  sim1Friction: 1.0,
  search: {},
  maxBursts: 4,
  nextHitGap: 0.1,
  nextHitSpeed: 1.5,
};

export interface ResponseContext {
  character: CharacterDefinition;
  library: MotionLibrary;
  physics: PhysicsService;
  search: SearchService;
  /** Window length and rate of the search database, to size simulation 1. */
  searchWindowFrames: number;
  searchRate: number;
  options?: Partial<ResponseOptions>;
}

const E = 'Burst.Respond';

export function resolveClip(lib: MotionLibrary, name: string, role: string): Clip {
  const c = lib.clips.find((x) => x.name === name);
  if (!c) {
    const names = lib.clips.slice(0, 12).map((x) => `"${x.name}"`).join(', ');
    throw new Error(`${E}: ${role}: unknown clip "${name}" (the library has ${lib.clips.length} clips: ${names}${lib.clips.length > 12 ? ', ...' : ''})`);
  }
  return c;
}

function checkNumber(name: string, v: number, lo: number, hi: number, unit: string): void {
  if (typeof v !== 'number' || !Number.isFinite(v) || v < lo || v > hi) {
    throw new Error(`${E}: ${name}: expected a number from ${lo} to ${hi} ${unit}, got ${String(v)}`);
  }
}

/** Fills the scenario's defaults and checks every field; throws a message naming the field and value. */
export function resolveScenario(lib: MotionLibrary, s: Scenario): Required<Omit<Scenario, 'distance'>> & { distance: number | undefined } {
  const r = {
    attackerClip: s.attackerClip,
    recipientClip: s.recipientClip,
    facingDeg: s.facingDeg,
    delay: s.delay ?? 0.15,
    friction: s.friction ?? 0.5,
    distance: s.distance,
    strength: s.strength ?? 1,
    attackerStart: s.attackerStart ?? 0,
    recipientStart: s.recipientStart ?? 0,
    recipientHold: s.recipientHold ?? false,
  };
  resolveClip(lib, r.attackerClip, 'attackerClip');
  resolveClip(lib, r.recipientClip, 'recipientClip');
  checkNumber('facingDeg', r.facingDeg, -360, 360, 'degrees');
  checkNumber('delay', r.delay, 0, 0.5, 's');
  checkNumber('friction', r.friction, 0, 5, '');
  checkNumber('strength', r.strength, 0.25, 4, '(playback speed factor)');
  checkNumber('attackerStart', r.attackerStart, 0, 1e6, 's');
  checkNumber('recipientStart', r.recipientStart, 0, 1e6, 's');
  if (r.distance !== undefined) checkNumber('distance', r.distance, 0.1, 20, 'm');
  return r;
}

const now = () => (typeof performance !== 'undefined' ? performance.now() : Date.now());

function toCandidate(m: SearchMatch): MatchCandidate {
  return { clip: m.clipName, clipTime: m.clipTime, handoverTime: m.handoverTime, alignment: m.alignment, distance: m.distance, breakdown: m.breakdown };
}

/** Joints of the legs: hips, knees, ankles (layout.ts JOINT_NAMES). */
export const LEG_JOINTS: readonly number[] = [9, 10, 11, 12, 13, 14];

function legScales(scale: number): Float32Array {
  const g = new Float32Array(JOINT_COUNT).fill(1);
  for (const j of LEG_JOINTS) g[j] = scale;
  return g;
}

function passCharacter(
  pose: Float32Array, vel: Float32Array, kp: number, kv: number, targets: Float32Array, passiveTicks: number, gainScales: Float32Array,
): PassCharacter {
  return { pose, vel, kp, kv, targets, passiveTicks, gainScales };
}

function stateOf(tr: Track, t: number): { pose: Float32Array; vel: Float32Array } {
  const pose = new Float32Array(POSE_STRIDE);
  const vel = new Float32Array(VEL_STRIDE);
  trackPose(tr, t, pose);
  trackVelocity(tr, t, vel);
  return { pose, vel };
}

/** What a burst starts from: the recipient's state, the motion it was playing, and an attacker or an impulse. */
export interface BurstStart {
  recipient: { pose: Float32Array; vel: Float32Array };
  /** The previous motion (for the controller's blend), from previousStart. */
  previous: Track;
  previousStart: number;
  delay: number;
  friction: number;
  attacker?: { state: { pose: Float32Array; vel: Float32Array }; track: Track; start: number };
  impulse?: PassSpec['impulse'];
}

/**
 * One burst: simulation 1, the search, simulation 2 and the final blend. The transition's K + 1
 * frames (at RECORD_RATE) run from the burst's start to the hand-over, T = K / RECORD_RATE seconds.
 */
export type Burst = Awaited<ReturnType<typeof runBurst>>;

export async function runBurst(ctx: ResponseContext, o: ResponseOptions, args: BurstStart) {
  const fps = RECORD_RATE;
  const legs = legScales(o.legGainScale);
  const attackerLegs = legScales(1);

  // Simulation 1: long enough for the latest hand-over plus a whole search window.
  const latest = o.search.latest ?? 1.0;
  const sim1Time = latest + (ctx.searchWindowFrames - 1) / ctx.searchRate;
  const frames1 = Math.ceil(sim1Time * fps - 1e-9) + 1;
  const ticks1 = (frames1 - 1) * TICKS_PER_FRAME + 1;
  const a = args.attacker;
  const attackerPoses = a ? trackPoses(a.track, a.start, CONTROL_RATE, ticks1) : null;
  const attackerSpec = (): PassCharacter | null =>
    a && attackerPoses
      ? {
          ...passCharacter(liftOutOfGround(ctx.character, a.state.pose), a.state.vel, o.attackerKp, o.attackerKv, jointTargetsOf(attackerPoses, ticks1), 0, attackerLegs),
          rootServo: { poses: attackerPoses, omega: o.attackerRootOmega, zeta: o.attackerRootZeta },
          activeTicks: Math.round(o.attackerSimTime * CONTROL_RATE),
        }
      : null;
  const rState = { pose: liftOutOfGround(ctx.character, args.recipient.pose), vel: args.recipient.vel };
  const hold = jointTargetsOf(rState.pose, 1);
  const tA = now();
  const attacker1 = attackerSpec();
  if (attacker1) attacker1.leaveAfterContact = o.attackerLeaveAfterContact;
  const rec1 = await ctx.physics.run({
    frames: frames1,
    friction: o.sim1Friction,
    recipient: passCharacter(rState.pose, rState.vel, o.kp * o.holdScale, o.kv * o.holdScale, hold, 0, legs),
    attacker: attacker1,
    impulse: args.impulse,
    coarseAfter: o.coarseAfter,
  });
  const tB = now();

  // Search: simulation 1 from the impact, the hand-over pushed past the end of contact.
  const found = await ctx.search.query({ bodies: rec1.recipientBodies, rate: fps, contactEndTime: rec1.contactEnd }, o.search);
  const tC = now();
  const m = found.best;
  const mClip = resolveClip(ctx.library, m.clipName, 'match');
  const K = Math.max(1, Math.round(m.handoverTime * fps));
  const T = K / fps;

  // Simulation 2: passive until the delay, then tracking the slerp from the previous motion to the found clip.
  const ticks2 = K * TICKS_PER_FRAME + 1;
  const prev = trackPoses(args.previous, args.previousStart, CONTROL_RATE, ticks2);
  const next = new Float32Array(ticks2 * POSE_STRIDE);
  for (let i = 0; i < ticks2; i++) samplePose(mClip, Math.max(0, m.clipTime - T + i / CONTROL_RATE), next, i * POSE_STRIDE);
  const desired = new Float32Array(ticks2 * 60);
  desiredRotations(prev, next, ticks2, CONTROL_RATE, args.delay, T, desired);
  const rec2 = await ctx.physics.run({
    frames: K + 1,
    friction: args.friction,
    recipient: passCharacter(rState.pose, rState.vel, o.kp, o.kv, desired, Math.round(args.delay * CONTROL_RATE), legs),
    attacker: attackerSpec(),
    impulse: args.impulse,
  });
  const tD = now();

  // Final blend: the found clip placed on simulation 2's last frame, its horizontal centre of mass
  // on simulation 2's and its heading on the pelvis's. (Lining up the centres of mass rather than
  // the roots keeps the displacement the physics gave the body: the clip's pose may carry its
  // pelvis several centimetres off its centre of mass.)
  const sim2 = rec2.recipientPoses;
  const lastS = K * POSE_STRIDE;
  const clipAt = new Float32Array(POSE_STRIDE);
  samplePose(mClip, m.clipTime, clipAt);
  const clipBodies = new Float32Array(BODY_FRAME_STRIDE);
  computeBodyTransforms(ctx.character, clipAt, 1, clipBodies);
  const cClip = [0, 0, 0], cSim = [0, 0, 0];
  centreOfMass(ctx.character, clipBodies, cClip);
  centreOfMass(ctx.character, rec2.recipientBodies, cSim, K * BODY_FRAME_STRIDE);
  const placement: Placement = placementFor(
    cClip[0]!, cClip[2]!, headingOf(clipAt, POSE_ROOT_ROT),
    cSim[0]!, cSim[2]!, headingOf(sim2, lastS + POSE_ROOT_ROT),
  );
  const clipFrames = new Float32Array((K + 1) * POSE_STRIDE);
  for (let k = 0; k <= K; k++) {
    samplePose(mClip, m.clipTime - T + k / fps, clipFrames, k * POSE_STRIDE);
    placePose(placement, clipFrames, k * POSE_STRIDE);
  }
  const transition = new Float32Array((K + 1) * POSE_STRIDE);
  blendTransition(sim2, clipFrames, K + 1, transition);
  liftAboveGround(ctx.character, transition, K);

  const warnings: string[] = [];
  if (rec1.diverged) warnings.push(`simulation 1 diverged: ${rec1.diverged}`);
  if (rec2.diverged) warnings.push(`simulation 2 diverged: ${rec2.diverged}`);
  return { K, T, m, mClip, placement, transition, clipFrames, rec1, rec2, found, frames1, warnings, times: { tA, tB, tC, tD } };
}

/**
 * A copy of `pose` raised, if need be, so that no body starts below the ground: captured frames
 * dip a few centimetres in places, and a simulation must not start inside the ground.
 */
function liftOutOfGround(def: CharacterDefinition, pose: Float32Array): Float32Array {
  const bodies = new Float32Array(BODY_FRAME_STRIDE);
  computeBodyTransforms(def, pose, 1, bodies);
  const low = frameLowestY(def, bodies, 0);
  const out = pose.slice();
  if (low < 0) out[1]! -= low;
  return out;
}

/**
 * The blend computes no collisions (as in the paper), so interpolated rotations can push a body
 * into the ground. Lifts each transition frame k by what it sinks below the ground beyond k / K of
 * the found clip's own sinking at the last frame, so the last frame stays exactly the clip's (the
 * captured data itself goes a few centimetres below the ground in places).
 */
function liftAboveGround(def: CharacterDefinition, poses: Float32Array, K: number): void {
  const bodies = new Float32Array((K + 1) * BODY_FRAME_STRIDE);
  computeBodyTransforms(def, poses, K + 1, bodies);
  const endSink = Math.max(0, -frameLowestY(def, bodies, K * BODY_FRAME_STRIDE));
  for (let k = 0; k < K; k++) {
    const sink = Math.max(0, -frameLowestY(def, bodies, k * BODY_FRAME_STRIDE));
    const lift = sink - (k / K) * endSink;
    if (lift > 0) poses[k * POSE_STRIDE + 1]! += lift;
  }
}

/** Computes the response to a scenario. */
export async function computeResponse(ctx: ResponseContext, scenario: Scenario): Promise<ResponseResult> {
  const t0 = now();
  const o: ResponseOptions = { ...DEFAULT_RESPONSE_OPTIONS, ...ctx.options };
  const def = ctx.character;
  const s = resolveScenario(ctx.library, scenario);
  const aClip = resolveClip(ctx.library, s.attackerClip, 'attackerClip');
  const rClip = resolveClip(ctx.library, s.recipientClip, 'recipientClip');
  const placed = placeSceneApart(def, aClip, rClip, {
    facing: (s.facingDeg * Math.PI) / 180,
    distance: s.distance,
    strength: s.strength,
    attackerStart: s.attackerStart,
    recipientStart: s.recipientStart,
    recipientHold: s.recipientHold,
  });
  const { scene, contact } = placed;
  const fps = RECORD_RATE;
  const resolvedBase = { ...s, attackerStart: placed.attackerStart, recipientStart: placed.recipientStart, distance: scene.distance };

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
      trajectories: null,
      timings: { sim1Ms: 0, searchMs: 0, sim2Ms: 0, blendMs: 0, totalMs: now() - t0 },
      quality: null,
      laterHits: [],
      warnings: [],
    };
  }

  // Rewind: the simulation starts at the last contact-check frame without contact.
  const ts = contact.startTime;
  const rState = stateOf(scene.recipient, ts);
  const aState = stateOf(scene.attacker, ts);
  const b = await runBurst(ctx, o, {
    recipient: rState,
    previous: scene.recipient,
    previousStart: ts,
    delay: s.delay,
    friction: s.friction,
    attacker: { state: aState, track: scene.attacker, start: ts },
  });
  const { K, T, m, rec2, found } = b;

  // Assemble both tracks at the display rate: before, transition, after.
  const nBefore = Math.round(ts * fps);
  const before = trackPoses(scene.recipient, 0, fps, nBefore);
  const out = finishRecipient(def, o, b, before, rState.pose);
  const n = out.frameCount;

  let ap = trackPoses(scene.attacker, 0, fps, n);
  blendAttackerInto(o, ap, rec2, nBefore, K);

  // Later hits (a one-two punch, which the paper could not handle): each starts a new burst from
  // the current state.
  let rp = out.poses, seg = out.segment;
  const later: LaterBurst[] = [];
  const warnings = [...b.warnings];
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
      recipient: r2, previous, previousStart: 0, delay: s.delay, friction: s.friction,
      attacker: { state: state(ap), track: scene.attacker, start: t2 },
    });
    const outN = finishRecipient(def, o, bn, rp.slice(0, k * POSE_STRIDE), r2.pose);
    outN.segment.set(seg.subarray(0, k), 0);
    rp = outN.poses;
    seg = outN.segment;
    const apN = trackPoses(scene.attacker, 0, fps, outN.frameCount);
    apN.set(ap.subarray(0, k * POSE_STRIDE), 0);
    blendAttackerInto(o, apN, bn.rec2, k, bn.K);
    ap = apN;
    warnings.push(...bn.warnings);
    later.push({ burst: bn, start: t2, quality: outN.quality });
    from = k + Math.round((bn.rec2.contactEnd + o.nextHitGap) * fps);
  }
  const nAll = rp.length / POSE_STRIDE;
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
    match: { ...toCandidate(m), alternatives: found.alternatives.map(toCandidate) },
    transition: { start: ts, end: ts + T },
    trajectories: out.trajectories,
    timings: stageTimes(t0, tE, [b, ...later.map((l) => l.burst)]),
    quality: out.quality,
    laterHits: later.map((l) => ({
      impactTime: l.start,
      match: { ...toCandidate(l.burst.m), alternatives: l.burst.found.alternatives.map(toCandidate) },
      transition: { start: l.start, end: l.start + l.burst.T },
      quality: l.quality,
    })),
    warnings,
  };
}

/**
 * Stage times of a response, ms, summed over its bursts: the two passes and the search; blendMs is
 * the rest (scene, blends, assembly, figures).
 */
function stageTimes(t0: number, tEnd: number, bursts: Burst[]): Timings {
  let sim1Ms = 0, searchMs = 0, sim2Ms = 0;
  for (const b of bursts) {
    sim1Ms += b.times.tB - b.times.tA;
    searchMs += b.times.tC - b.times.tB;
    sim2Ms += b.times.tD - b.times.tC;
  }
  const totalMs = tEnd - t0;
  return { sim1Ms, searchMs, sim2Ms, blendMs: totalMs - sim1Ms - searchMs - sim2Ms, totalMs };
}

interface LaterBurst {
  burst: Burst;
  start: number;
  quality: ReturnType<typeof finishRecipient>['quality'];
}

/** The attacker after a burst at frame `at`: its simulation for a few frames, then back to its clip. */
function blendAttackerInto(o: ResponseOptions, ap: Float32Array, rec2: PassRecord, at: number, K: number): void {
  const fps = RECORD_RATE;
  const follow = Math.min(Math.round(o.attackerFollowTime * fps), K);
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

const _cA = new Float32Array(BODY_FRAME_STRIDE);
const _cB = new Float32Array(BODY_FRAME_STRIDE);
const _sA = new Float64Array(6 * 16);
const _sB = new Float64Array(6 * 16);

/**
 * The first frame in [from, until) at which, checked at CONTACT_CHECK_RATE, a strike lands: the
 * attacker's hand or foot touches the recipient moving faster than minSpeed (m/s), so that a body
 * merely resting against the other (the blend computes no collisions) is no new hit. Returns the
 * frame of the check before it (where the new burst starts), or -1.
 */
function nextContact(def: CharacterDefinition, rp: Float32Array, ap: Float32Array, from: number, until: number, minSpeed: number): number {
  const stride = Math.round(RECORD_RATE / CONTACT_CHECK_RATE);
  const proxies = capsuleProxies(def);
  for (let k = Math.max(from, stride); k < until; k += stride) {
    computeBodyTransforms(def, rp.subarray(k * POSE_STRIDE, (k + 1) * POSE_STRIDE), 1, _cA);
    computeBodyTransforms(def, ap.subarray(k * POSE_STRIDE, (k + 1) * POSE_STRIDE), 1, _cB);
    worldSegments(proxies, _cA, 0, _sA);
    worldSegments(proxies, _cB, 0, _sB);
    const hit = deepestOverlap(proxies, _sB, _sA);
    if (hit.depth <= 0 || !STRIKING_BODIES.includes(hit.a)) continue;
    computeBodyTransforms(def, ap.subarray((k - stride) * POSE_STRIDE, (k - stride + 1) * POSE_STRIDE), 1, _cA);
    const o = hit.a * BODY_STRIDE;
    const speed = Math.hypot(_cB[o]! - _cA[o]!, _cB[o + 1]! - _cA[o + 1]!, _cB[o + 2]! - _cA[o + 2]!) * CONTACT_CHECK_RATE;
    if (speed >= minSpeed) return k - stride;
  }
  return -1;
}

/**
 * The recipient's whole track from a burst: `before` (mocap up to the burst, nBefore frames), the
 * transition, then the found clip for up to afterTime; with its segments, quality and plots.
 * `startPose` is the pose the previous motion has at the burst's start (for the splice-in seam).
 */
export function finishRecipient(def: CharacterDefinition, o: ResponseOptions, b: Burst, before: Float32Array, startPose: Float32Array) {
  const fps = RECORD_RATE;
  const { K, m, mClip, placement, transition, clipFrames, rec1, rec2, frames1 } = b;
  const nBefore = before.length / POSE_STRIDE;
  const afterFrames = Math.max(0, Math.min(Math.round(o.afterTime * fps), Math.floor((clipDuration(mClip) - m.clipTime) * fps)));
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
  const quality = measureQuality(def, rp, bodies, fps, nBefore, nBefore + K, startPose, clipFrames.subarray(K * POSE_STRIDE));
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
    quality,
    trajectories: {
      times,
      sim1WaistY: waist(rec1.recipientBodies, frames1),
      sim2WaistY: waist(rec2.recipientBodies, K + 1),
      blendWaistY: waist(bodies, K + 1, nBefore),
      sim2TorqueNorm: rec2.torqueNorm,
    },
  };
}
