/**
 * One burst (paper sections 3 and 4): simulation 1 from the impact state, the search for the clip
 * to return to, simulation 2 with the controller tracking a slerp toward that clip after the
 * reaction delay, and the final blend of simulation 2 over the found clip.
 */
import { BODY_COUNT, BODY_FRAME_STRIDE, JOINT_COUNT, POSE_ROOT_ROT, POSE_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import type { Clip } from '../motion/clip.ts';
import { centreOfMass, computeBodyTransforms } from '../motion/fk.ts';
import { samplePose } from '../motion/sample.ts';
import type { SearchMatch } from '../search/search.ts';
import { REACH_HORIZON } from '../search/reach.ts';
import { firstHandoverFrame } from '../search/query.ts';
import { blendTransition, blendWeight, limitRootSpeed, limitRotationSpeed } from './blend.ts';
import { desiredRotations, heldTicks } from './desired.ts';
import { lockFeet } from './feet.ts';
import { liftSwingFeet, standOnGround, settleOnGround, stepFeet } from './swing.ts';
import { chooseMatch, type MatchConstraints } from './match-choice.ts';
import { resolveClip, type ResponseContext, type ResponseOptions } from './options.ts';
import { CONTROL_RATE, jointTargetsOf, RECORD_RATE, TICKS_PER_FRAME, type PassCharacter, type PassSpec } from './passes.ts';
import { clipPlacement, placePose, type Placement } from './placement.ts';
import { frameLowestY } from './quality.ts';
import { STRIKE_CONTACT_WINDOW, trackPose, trackPoses, type Track } from './scene.ts';
import { strikingLimb } from './strike.ts';
import { quatAngleBetween } from '../motion/quat.ts';

/** Joints of the legs: hips, knees, ankles (layout.ts JOINT_NAMES). */
export const LEG_JOINTS: readonly number[] = [9, 10, 11, 12, 13, 14];

function legScales(scale: number): Float32Array {
  const g = new Float32Array(JOINT_COUNT).fill(1);
  for (const j of LEG_JOINTS) g[j] = scale;
  return g;
}

/** Per-body mass factors: `strength` on the striking limb (strike.ts strikingLimb), 1 elsewhere. */
export function strikeMassScales(strikeBody: number, strength: number): Float32Array {
  const m = new Float32Array(BODY_COUNT).fill(1);
  for (const b of strikingLimb(strikeBody)) m[b] = strength;
  return m;
}

/** What a burst starts from: the recipient's state, the motion it was playing, and an attacker or an impulse. */
export interface BurstStart {
  recipient: { pose: Float32Array; vel: Float32Array };
  /** The previous motion (for the controller's blend), from previousStart. */
  previous: Track;
  previousStart: number;
  delay: number;
  friction: number;
  attacker?: {
    state: { pose: Float32Array; vel: Float32Array };
    track: Track;
    start: number;
    /** The striking body, the strike's moment (seconds after the burst's start, 0 if past) and its strength. */
    strikeBody: number;
    strikeAt: number;
    strength: number;
  };
  impulse?: PassSpec['impulse'];
  /** What the found clip must respect (with an attacker); without, the search's best is taken. */
  constraints?: MatchConstraints;
  /**
   * Hears a game's hit's first frames (0 to leadFrames, simulation 2's own) as soon as simulation
   * 2's head has them, before the search is done; the burst's transition starts with them, bit for bit.
   */
  onLead?: (poses: Float32Array) => void;
}

/**
 * One burst: simulation 1, the search, simulation 2 and the final blend. The transition's K + 1
 * frames (at RECORD_RATE) run from the burst's start to the hand-over, T = K / RECORD_RATE seconds.
 */
export type Burst = Awaited<ReturnType<typeof runBurst>>;

const now = () => (typeof performance !== 'undefined' ? performance.now() : Date.now());

export async function runBurst(ctx: ResponseContext, o: ResponseOptions, args: BurstStart) {
  const fps = RECORD_RATE;
  const def = ctx.character;
  const legs = legScales(o.legGainScale);
  const attackerLegs = legScales(1);

  // Simulation 1: long enough for the latest hand-over plus a whole search window.
  const latest = o.search.latest ?? 1.0;
  const sim1Time = latest + (ctx.searchWindowFrames - 1) / ctx.searchRate;
  const frames1 = Math.ceil(sim1Time * fps - 1e-9) + 1;
  const ticks1 = (frames1 - 1) * TICKS_PER_FRAME + 1;
  const a = args.attacker;
  const attackerPoses = a ? trackPoses(a.track, a.start, CONTROL_RATE, ticks1) : null;
  const attackerTicks = a ? Math.round(Math.max(o.attackerSimTime, a.strikeAt + o.attackerSimAfterStrike) * CONTROL_RATE) : 0;
  const massScales = a ? strikeMassScales(a.strikeBody, a.strength) : undefined;
  const attackerSpec = (): PassCharacter | null =>
    a && attackerPoses
      ? {
          pose: liftOutOfGround(def, a.state.pose), vel: a.state.vel, kp: o.attackerKp, kv: o.attackerKv,
          targets: jointTargetsOf(attackerPoses, ticks1), passiveTicks: 0, gainScales: attackerLegs, massScales, feedForward: true,
          rootServo: { poses: attackerPoses, omega: o.attackerRootOmega, zeta: o.attackerRootZeta },
          activeTicks: attackerTicks,
          stayTicks: Math.round((a.strikeAt + STRIKE_CONTACT_WINDOW) * CONTROL_RATE),
        }
      : null;
  const rState = { pose: liftOutOfGround(def, args.recipient.pose), vel: args.recipient.vel };
  const hold = jointTargetsOf(rState.pose, 1);
  const tA = now();
  const attacker1 = attackerSpec();
  if (attacker1) attacker1.leaveAfterContact = o.attackerLeaveAfterContact;
  const rec1 = await ctx.physics.run({
    frames: frames1,
    friction: o.sim1FrictionRatio * args.friction,
    recipient: { pose: rState.pose, vel: rState.vel, kp: o.kp * o.holdScale, kv: o.kv * o.holdScale, targets: hold, passiveTicks: 0, gainScales: legs },
    attacker: attacker1,
    impulse: args.impulse,
    coarseAfter: a ? o.coarseAfter : Math.max(o.coarseAfter, IMPULSE_FINE_TIME),
    coarseSteps: o.coarseStepsPerFrame,
    blow: a ? { window: a.strikeAt + BLOW_WINDOW, bodies: ALL_BODIES } : undefined,
  });
  const tB = now();
  // Simulation 2's head (pass-head.ts): until the reaction delay is over its controller tracks the
  // previous motion, whatever the search finds, so the physics runs those ticks while the search
  // runs (in the page's workers, side by side), and simulation 2 carries on from them.
  const held = heldTicks(args.delay, CONTROL_RATE);
  const headSpec = (): PassSpec => {
    const prevHead = trackPoses(args.previous, args.previousStart, CONTROL_RATE, held);
    const holdHead = new Float32Array(held * 4 * JOINT_COUNT);
    desiredRotations(prevHead, prevHead.slice(), held, CONTROL_RATE, args.delay, args.delay + 1, holdHead);
    return sim2Spec(Math.ceil(held / TICKS_PER_FRAME) + 1, holdHead);
  };
  const sim2Spec = (frames: number, targets: Float32Array): PassSpec => ({
    frames,
    friction: args.friction,
    recipient: { pose: rState.pose, vel: rState.vel, kp: o.kp, kv: o.kv, targets, passiveTicks: 0, gainScales: legs },
    attacker: attackerSpec(),
    impulse: args.impulse,
    coarseAfter: a ? o.coarseAfter : undefined,
    coarseSteps: o.coarseStepsPerFrame,
    blow: a ? { window: a.strikeAt + BLOW_WINDOW, bodies: ALL_BODIES } : undefined,
  });
  // A head that fails (its worker died) leaves simulation 2 to run whole, and report what it meets.
  const head = ctx.physics.head ? ctx.physics.head(headSpec(), held).catch(() => null) : null;
  // In-process the head ran just now: simulation 2's time, not the search's.
  const headMs = now() - tB;

  // Search: simulation 1 from the impact, the hand-over no earlier than the end of contact, the
  // strike's moment and the delay plus the controller's least time to act.
  const searchOpts = { ...o.search };
  const latestAllowed = latest - 1 / ctx.searchRate;
  searchOpts.earliest = Math.min(latestAllowed, Math.max(o.search.earliest ?? 0.1, args.delay + o.minActiveTime, (a?.strikeAt ?? 0) + 0.1));
  // A game's hit may keep the reaction delay's frames as simulation 2 makes them (leadFrames,
  // options.impulseLead), and hand them on as soon as the head has them.
  const kMin = Math.max(1, Math.round((firstHandoverFrame(searchOpts.earliest, ctx.searchRate) / ctx.searchRate) * fps));
  const lead = a ? 0 : leadFrames(args.delay, kMin, o.impulseLead);
  let sent: Float32Array | null = null;
  if (lead > 0 && args.onLead && head) {
    const onLead = args.onLead;
    void head.then((h) => {
      if (h && h.recipientPoses.length >= (lead + 1) * POSE_STRIDE) onLead((sent = leadPoses(h.recipientPoses, lead)));
    });
  }
  const reach = { reach: hitReach(def, o, args, a ? rec1.blowImpulse : (args.impulse?.impulse ?? [0, 0, 0])), weight: o.reachWeight, tolerance: o.reachTolerance };
  const found = await ctx.search.query({ bodies: rec1.recipientBodies, rate: fps, contactEndTime: rec1.contactEnd, reach }, searchOpts);
  const tC = now();
  // The response is pushed: PUSH_CHECK_TIME after the impact its centre of mass is at least
  // pushMargin farther from the attacker than the no-hit motion's. (Not simulation 1's: a held
  // pose in a narrow stance topples on its own within a second, hit or not.)
  const constraints = args.constraints ? { ...args.constraints, noHitDistance: args.constraints.noHitDistance + o.pushMargin } : undefined;
  const sim1 = { poses: rec1.recipientPoses, bodies: rec1.recipientBodies, frames: frames1 };
  const candidates = [found.best, ...found.alternatives];
  let m = constraints ? chooseMatch(def, ctx, candidates, constraints, o, sim1, args.delay) : found.best;

  // Simulation 2 for a match, and where its found clip goes (the stage times count simulation 2's physics as its own).
  let physics2Ms = 0;
  const steps = { one: rec1.steps.one, two: rec1.steps.two, besideSearch: { one: 0, two: 0 } };
  const secondPass = async (m: SearchMatch) => {
    const mClip = resolveClip(ctx.library, m.clipName, 'match');
    const K = Math.max(1, Math.round(m.handoverTime * fps));
    const T = K / fps;
    // Simulation 2 (paper section 4): the controller keeps tracking the previous motion until the
    // reaction delay has passed ("a deliberate delay before changing the desired values"), then the
    // slerp from it to the found clip.
    const ticks2 = K * TICKS_PER_FRAME + 1;
    const prev = trackPoses(args.previous, args.previousStart, CONTROL_RATE, ticks2);
    const next = new Float32Array(ticks2 * POSE_STRIDE);
    for (let i = 0; i < ticks2; i++) samplePose(mClip, Math.max(0, m.clipTime - T + i / CONTROL_RATE), next, i * POSE_STRIDE);
    const desired = new Float32Array(ticks2 * 4 * JOINT_COUNT);
    desiredRotations(prev, next, ticks2, CONTROL_RATE, args.delay, T, desired);
    const tP = now();
    const rec2 = await ctx.physics.run(sim2Spec(K + 1, desired), await head);
    physics2Ms += now() - tP;
    steps.one += rec2.steps.one;
    steps.two += rec2.steps.two;
    // The found clip placed on simulation 2's last frame (clipPlacement), and the turn of the pelvis
    // the final blend must make to join it there.
    const clipAt = new Float32Array(POSE_STRIDE);
    samplePose(mClip, m.clipTime, clipAt);
    const placement = clipPlacement(def, clipAt, rec2.recipientPoses, rec2.recipientBodies, K);
    placePose(placement, clipAt);
    const turn = quatAngleBetween(rec2.recipientPoses, K * POSE_STRIDE + POSE_ROOT_ROT, clipAt, POSE_ROOT_ROT);
    return { m, mClip, K, T, rec2, placement, turn };
  };
  let pass = await secondPass(m);
  // Simulation 2 can end a fall otherwise than simulation 1, which the search compared (its
  // controller acts where simulation 1's only holds): on its back where simulation 1 lay on its
  // side. The blend would then turn the whole body over to reach the clip, through upright (the
  // knockdown preset: a walker kicked onto its back, blended into a crawl, stood up and dived
  // forward; its pelvis turned 3.0 rad at the hand-over). Past o.maxHandoverTurn the search is asked
  // again, on simulation 2's own frames, for the latest hand-over they hold a whole window for
  // (earlier ones compare the body before it fell, and find a dance), and its match is kept if the
  // blend's turn to it is smaller (that knockdown: 1.1 rad, onto the crawl from the floor).
  if (pass.turn > o.maxHandoverTurn) {
    const frames2 = pass.K + 1;
    const at = Math.floor(((frames2 - 1) / fps - (ctx.searchWindowFrames - 1) / ctx.searchRate) * ctx.searchRate + 1e-9) / ctx.searchRate;
    if (at >= searchOpts.earliest) {
      const sim2 = { poses: pass.rec2.recipientPoses, bodies: pass.rec2.recipientBodies, frames: frames2 };
      const again = await ctx.search.query({ bodies: sim2.bodies, rate: fps, contactEndTime: pass.rec2.contactEnd, reach }, { ...searchOpts, earliest: at, latest: at });
      const m2 = constraints ? chooseMatch(def, ctx, [again.best, ...again.alternatives], constraints, o, sim2, args.delay) : again.best;
      const p2 = await secondPass(m2);
      if (p2.turn < pass.turn) {
        pass = p2;
        m = m2;
      }
    }
  }
  const { mClip, K, T, rec2, placement } = pass;
  const kept = await head;
  if (kept) {
    steps.one += kept.steps.one;
    steps.two += kept.steps.two;
    steps.besideSearch = { ...kept.steps };
  }
  const tD = tC + physics2Ms;

  // Final blend; it starts when the blow is over (options.contactHold).
  const blendHold = Math.min(Math.ceil(rec2.contactEnd * fps - 1e-9), Math.floor(K * o.contactHold));
  const { clipFrames, transition, feet } = blendOnto(def, rec2.recipientPoses, mClip, m.clipTime, K, placement, blendHold, lead);

  const warnings: string[] = [];
  // The frames handed on early are the transition's first, bit for bit (simulation 2 resumes its
  // head, pass-head.ts); said, were they ever not.
  const first = sent as Float32Array | null;
  if (first && !first.every((v, i) => Object.is(v, transition[i]))) warnings.push(`the first ${lead + 1} frames streamed before the search differ from the result's`);
  if (rec1.diverged) warnings.push(`simulation 1 diverged: ${rec1.diverged}`);
  if (rec2.diverged) warnings.push(`simulation 2 diverged: ${rec2.diverged}`);
  return { K, T, m, mClip, placement, blendHold, lead, transition, clipFrames, feet, rec1, rec2, found, frames1, constraints, warnings, times: { tA, tB, tC, tD, headMs }, steps };
}

/**
 * How far the hit should carry the body over the search's REACH_HORIZON, world (x, z), metres:
 * the no-hit motion's reach (its centre of mass's farthest horizontal displacement over the
 * horizon, as reach.ts measures a clip's) plus the blow's horizontal velocity change (impulse
 * over the body's mass), less the o.reachStanceSpeed the stance absorbs in place, carried for
 * o.reachCarry seconds, that part at most o.maxBlowReach long.
 * The search's reach target.
 */
export function hitReach(def: CharacterDefinition, o: ResponseOptions, args: BurstStart, impulse: readonly number[]): [number, number] {
  let mass = 0;
  for (const b of def.bodies) mass += b.mass;
  const c0 = [0, 0];
  let rx = 0, rz = 0, far = 0;
  for (let k = 0; k <= REACH_HORIZON * RECORD_RATE; k += 2) {
    trackPose(args.previous, args.previousStart + k / RECORD_RATE, _pa);
    computeBodyTransforms(def, _pa, 1, _bb);
    centreOfMass(def, _bb, _c);
    if (k === 0) {
      c0[0] = _c[0]!; c0[1] = _c[2]!;
    }
    const x = _c[0]! - c0[0]!, z = _c[2]! - c0[1]!;
    if (x * x + z * z > far) {
      far = x * x + z * z; rx = x; rz = z;
    }
  }
  // The part of the velocity change the stance absorbs in place (options.ts reachStanceSpeed) carries nothing.
  const vx = impulse[0]! / mass, vz = impulse[2]! / mass, v = Math.hypot(vx, vz);
  const carried = v > 0 ? (o.reachCarry * Math.max(0, v - o.reachStanceSpeed)) / v : 0;
  let bx = carried * vx, bz = carried * vz;
  const bl = Math.hypot(bx, bz);
  if (bl > o.maxBlowReach) {
    bx *= o.maxBlowReach / bl; bz *= o.maxBlowReach / bl;
  }
  return [rx + bx, rz + bz];
}

/** No rotation of the transition turns faster than this between frames, rad/s (blend.ts limitRotationSpeed). */
export const MAX_ROTATION_SPEED = 35;
/** ... and no root moves faster than this, m/s (blend.ts limitRootSpeed). */
export const MAX_ROOT_SPEED = 4.5;
/** ... or than simulation 2 or the found clip moves its own root, plus this for the blend's correction, m/s. */
export const ROOT_CORRECTION_SPEED = 1.5;

/**
 * The final blend of simulation 2's K + 1 frames over the found clip placed by `placement`, its
 * last frame at clipTime: the placed clip frames and the blended transition (simulation 2's alone
 * for its first `hold` frames: blendTransition), with its planted feet held by two-bone IK
 * (feet.ts; the first and last frames untouched). Frames 0 to `lead` are simulation 2's own (as
 * leadPoses limits their joints' speed), and the blend and its feet act on frames lead to K alone
 * (leadFrames).
 */
export function blendOnto(def: CharacterDefinition, sim2All: Float32Array, clip: Clip, clipTime: number, K: number, placement: Placement, hold = 0, lead = 0) {
  const fps = RECORD_RATE;
  const T = K / fps;
  const clipFrames = new Float32Array((K + 1) * POSE_STRIDE);
  for (let k = 0; k <= K; k++) {
    samplePose(clip, clipTime - T + k / fps, clipFrames, k * POSE_STRIDE);
    placePose(placement, clipFrames, k * POSE_STRIDE);
  }
  const transition = new Float32Array((K + 1) * POSE_STRIDE);
  // The stages below see frames lead .. K as their whole track (their frame 0 kept as it is), and
  // simulation 2 there with its frame at the lead as leadPoses has it.
  const n = K - lead, out = transition.subarray(lead * POSE_STRIDE);
  let sim2 = sim2All.subarray(0, (K + 1) * POSE_STRIDE);
  if (lead > 0) {
    const first = leadPoses(sim2All, lead);
    transition.set(first);
    sim2 = sim2All.slice(lead * POSE_STRIDE, (K + 1) * POSE_STRIDE);
    sim2.set(first.subarray(lead * POSE_STRIDE));
  }
  const clipPart = clipFrames.subarray(lead * POSE_STRIDE);
  const held = Math.max(0, hold - lead);
  blendTransition(def, sim2, clipPart, n + 1, out, held);
  // The blend drags feet the clip lifts along the ground, and slides the ones it plants (the root
  // error is spread over the transition): lift the first to the clip's swing, hold the others.
  liftSwingFeet(def, out, clipPart, n + 1, sim2, (k) => blendWeight(k, n, held));
  // Plants found in the clip first (its anchors at the end), then any slow plant left in the result.
  const feet = lockFeet(def, out, n + 1, { fps, keepFirstFrame: true, detectFrom: clipPart });
  lockFeet(def, out, n + 1, { fps, keepFirstFrame: true });
  // A foot that stood at the impact stays where simulation 2 keeps it until it lifts, however fast
  // the blend drags it: held, or slipping as the physics slipped it on the ground.
  lockFeet(def, out, n + 1, { fps, keepFirstFrame: true, holdFromStart: true, slideWith: sim2 });
  // The body down where it hangs above a floor simulation 2 stands on, so that the steps see the
  // feet where they stand (a foot sliding in the air is no skate to step over; on the floor it is).
  const dropped = settleOnGround(def, out, n + 1, sim2);
  // A foot down at both ends in different places could only slide between them: it steps.
  stepFeet(def, out, n + 1);
  // Where simulation 2 stands and the blend holds both feet off the floor, a foot that hardly moves stands.
  standOnGround(def, out, n + 1, sim2);
  // Where simulation 2 has weight on the floor and the blend's posture hangs above it, the body comes down.
  settleOnGround(def, out, n + 1, sim2, dropped);
  limitRotationSpeed(out, n + 1, MAX_ROTATION_SPEED / fps);
  limitRootSpeed(out, n + 1, MAX_ROOT_SPEED / fps, [sim2, clipPart], ROOT_CORRECTION_SPEED / fps);
  return { clipFrames, transition, feet };
}

/**
 * A burst's first frames, 0 to `lead` (leadFrames): simulation 2's, each rotation turned toward the
 * frame before until it turns at most MAX_ROTATION_SPEED (a forward pass of limitRotationSpeed, so
 * each frame depends on those before it alone, and the frames are final with simulation 2's head).
 */
export function leadPoses(sim2: Float32Array, lead: number): Float32Array {
  const out = sim2.slice(0, (lead + 1) * POSE_STRIDE);
  limitRotationSpeed(out, lead + 1, MAX_ROTATION_SPEED / RECORD_RATE, true);
  return out;
}

/** The fewest frames the blend may have after a burst's lead (leadFrames), 0.1 s at RECORD_RATE. */
export const MIN_BLEND_FRAMES = 6;

/**
 * How many frames of a game's hit (a burst with an impulse, no attacker) stay simulation 2's own
 * after its first (options.impulseLead): at most those of the reaction delay, simulation 2's head
 * (pass-head.ts heldTicks), which do not depend on the match and so are final before the search
 * is done (the stream delivers them first, stream.ts). The blend then joins the found clip over
 * the frames from there to the hand-over, kMin of them at the fewest (the first the search may
 * find): where that would leave it fewer than MIN_BLEND_FRAMES, 0 (the blend over the whole
 * transition).
 */
export function leadFrames(delay: number, kMin: number, leadTime: number): number {
  const p = Math.min(Math.floor(heldTicks(delay, CONTROL_RATE) / TICKS_PER_FRAME), Math.floor(leadTime * RECORD_RATE + 1e-9));
  return p > 0 && kMin - p >= MIN_BLEND_FRAMES ? p : 0;
}

const _pa = new Float32Array(POSE_STRIDE);
const _bb = new Float32Array(BODY_FRAME_STRIDE);
const _c = [0, 0, 0];

/**
 * A game's impulse (no attacker) keeps simulation 1's fine step this long after it, seconds, and
 * simulation 2's throughout, as before options.coarseAfter went to 0 for the attacker's passes:
 * the quality and reactions grids that measured that have no impulse.
 */
export const IMPULSE_FINE_TIME = 0.1;

/** The blow (ResponseResult.blow) is the contacts' impulse up to this long after the strike's moment, seconds. */
export const BLOW_WINDOW = 0.2;
const ALL_BODIES: readonly number[] = Array.from({ length: BODY_COUNT }, (_, b) => b);

/**
 * A copy of `pose` raised, if need be, so that no body starts below the ground: captured frames
 * dip a few centimetres in places, and a simulation must not start inside the ground.
 */
export function liftOutOfGround(def: CharacterDefinition, pose: Float32Array): Float32Array {
  const bodies = new Float32Array(BODY_FRAME_STRIDE);
  computeBodyTransforms(def, pose, 1, bodies);
  const low = frameLowestY(def, bodies, 0);
  const out = pose.slice();
  if (low < 0) out[1]! -= low;
  return out;
}
