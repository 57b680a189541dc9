/**
 * Swing feet for the final blend. Where the found clip has a foot in the air (a step under way)
 * while simulation 2 has it on the ground, the blend moves that foot from the simulation's place
 * toward the clip's with its sole still on the floor: a foot dragged along the ground. Here the
 * foot is lifted, by two-bone IK (feet.ts), to at least the clip's own swing height at that
 * moment, so the step the clip takes is a step in the result too. The lift rises and falls no
 * faster than SWING_LIFT_RATE and is zero at the first and last frames, so those stay exact.
 */
import { BODY_FRAME_STRIDE, BODY_STRIDE, POSE_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import { computeBodyTransforms } from '../motion/fk.ts';
import { quatSlerp } from '../motion/quat.ts';
import { twoBoneIk, type Leg } from './ik.ts';
import { bodyLowestY, footSkate, frameLowestY } from './quality.ts';
import { RECORD_RATE } from './rates.ts';

/** A clip's foot is in its swing while its sole is higher than this above the ground, metres. */
export const SWING_HEIGHT = 0.03;
/** Largest change of the lift between two frames, metres (1.5 m/s at 60 fps). */
export const SWING_LIFT_RATE = 0.025;

/** A simulated body stands on the ground in a frame whose lowest point is lower than this, metres (the quality audit's floating rule). */
export const STANDS_ON_GROUND = 0.01;

/**
 * The smallest profile at frame k of `frames` that is at or above every positive need[j] (j inner
 * frames), changes by at most SWING_LIFT_RATE a frame and is zero at both ends: a tent envelope,
 * capped by the ramps from the ends.
 */
function rateEnvelope(need: Float64Array, frames: number, k: number): number {
  let l = 0;
  for (let j = 1; j < frames - 1; j++) if (need[j]! > 0) l = Math.max(l, need[j]! - SWING_LIFT_RATE * Math.abs(j - k));
  return Math.min(l, SWING_LIFT_RATE * k, SWING_LIFT_RATE * (frames - 1 - k));
}

/** A foot the blend moves more than this from simulation 2's between two frames is dragged, metres (0.24 m/s at 60 fps). */
export const DRAG_STEP = 0.004;

const FEET: readonly { leg: Leg; foot: number }[] = [{ leg: 'right', foot: 12 }, { leg: 'left', foot: 15 }];
const _target = new Float64Array(3);

/**
 * Lifts, in place, each foot of `frames` poses (the blend of `sim` into `clip`, the found clip
 * placed over the same frames, at the clip's weight `weight(k)`) whose sole is below where the
 * blend takes it, where the clip's foot swings (sole above SWING_HEIGHT): the sole's height blended
 * as the posture is, (1 - w) of the simulation's plus w of the clip's. So a foot the simulation
 * keeps on the ground stays there while the blend has hardly begun (lifted to the clip's full
 * swing from the first frame, a planted foot rose 5 cm off the floor in two frames at the impact
 * and hovered there), and follows the clip's step as the clip takes over; but a foot the blend
 * moves away from simulation 2's faster than DRAG_STEP a frame is lifted to the clip's whole swing, as a
 * step, one foot at a time (the clip's lower foot keeps the blended height where both swing). Frames
 * 0 and frames - 1 are not written. Returns the largest lift, metres.
 */
export function liftSwingFeet(
  def: CharacterDefinition, poses: Float32Array, clip: Float32Array, frames: number, sim: Float32Array, weight: (k: number) => number,
): number {
  if (frames < 3) return 0;
  const pb = new Float32Array(frames * BODY_FRAME_STRIDE);
  const cb = new Float32Array(frames * BODY_FRAME_STRIDE);
  const sb = new Float32Array(frames * BODY_FRAME_STRIDE);
  computeBodyTransforms(def, poses, frames, pb);
  computeBodyTransforms(def, clip, frames, cb);
  computeBodyTransforms(def, sim, frames, sb);
  // Per foot and frame: the lift to where the blend takes the sole, and to the clip's whole swing.
  const blended = [new Float64Array(frames), new Float64Array(frames)];
  const full = [new Float64Array(frames), new Float64Array(frames)];
  const clipSole = [new Float64Array(frames), new Float64Array(frames)];
  for (let f = 0; f < 2; f++) {
    const foot = FEET[f]!.foot;
    for (let k = 1; k < frames - 1; k++) {
      const hc = (clipSole[f]![k] = bodyLowestY(def, cb, k * BODY_FRAME_STRIDE, foot));
      if (!(hc > SWING_HEIGHT)) continue;
      const hp = bodyLowestY(def, pb, k * BODY_FRAME_STRIDE, foot);
      const w = weight(k);
      blended[f]![k] = Math.max(0, (1 - w) * bodyLowestY(def, sb, k * BODY_FRAME_STRIDE, foot) + w * hc - hp);
      // A foot the blend drags along the ground (away from simulation 2's) is lifted to the clip's
      // whole swing, as the clip's step.
      const o0 = (k - 1) * BODY_FRAME_STRIDE + foot * BODY_STRIDE, o1 = (k + 1) * BODY_FRAME_STRIDE + foot * BODY_STRIDE;
      const dx = pb[o1]! - sb[o1]! - (pb[o0]! - sb[o0]!), dz = pb[o1 + 2]! - sb[o1 + 2]! - (pb[o0 + 2]! - sb[o0 + 2]!);
      full[f]![k] = Math.hypot(dx, dz) > 2 * DRAG_STEP ? Math.max(0, hc - hp) : blended[f]![k]!;
    }
  }
  // A step lifts one foot: where the clip has both in the air (a jump) the one lower in the clip
  // keeps the blended height, so the body does not hang above a floor that simulation 2 stands on.
  for (let k = 1; k < frames - 1; k++) {
    if (full[0]![k]! > blended[0]![k]! && full[1]![k]! > blended[1]![k]!) {
      const stance = clipSole[0]![k]! <= clipSole[1]![k]! ? 0 : 1;
      full[stance]![k] = blended[stance]![k]!;
    }
  }
  const lift = new Float64Array(frames);
  let most = 0;
  for (let f = 0; f < 2; f++) {
    const { leg, foot } = FEET[f]!;
    const need = full[f]!;
    if (!need.some((v) => v > 0)) continue;
    for (let k = 0; k < frames; k++) lift[k] = rateEnvelope(need, frames, k);
    for (let k = 1; k < frames - 1; k++) {
      if (!(lift[k]! > 0)) continue;
      const o = k * BODY_FRAME_STRIDE + foot * BODY_STRIDE;
      _target[0] = pb[o]!;
      _target[1] = pb[o + 1]! + lift[k]!;
      _target[2] = pb[o + 2]!;
      twoBoneIk(def, poses, k * POSE_STRIDE, leg, _target);
      most = Math.max(most, lift[k]!);
    }
  }
  return most;
}

/** A foot down at both ends of the transition that must go farther than this between them takes a step, metres. */
export const STEP_DISTANCE = 0.04;
/** A foot counts as down at an end of the transition while its sole is lower than this, metres. */
export const STEP_DOWN_HEIGHT = 0.04;
/** A step's lift at its highest, metres (above PLANTED_LOW_HEIGHT of quality.ts, so the foot reads as off the ground). */
export const STEP_HEIGHT = 0.1;
/** A foot whose sole rises higher than this between the ends steps already, metres. */
export const STEP_STEPPED_HEIGHT = 0.08;
/** Fewest frames a step takes: a shorter transition leaves its feet to lockFeet. */
export const STEP_MIN_FRAMES = 6;

/** Frames over which a foot held on the ground settles from, and back to, the first and last frames' height, where that is above the ground. */
export const SETTLE_FRAMES = 3;
/** A foot supports the body while its sole is lower than this, metres (the quality audit's floating rule allows 3 cm). */
export const SUPPORT_HEIGHT = 0.025;

const _p0 = new Float64Array(7);
const _p1 = new Float64Array(7);
const _rot = new Float64Array(4);

/**
 * One foot's move in stepFeet, over frames a..b (held at `from` before a if `hold`, at `to` after
 * b if `to` is a place): from a place (the foot body's position and rotation, 7 floats) to a place or
 * onto the foot's own track; a foot on the ground lifts by `height` on the way, one in the air
 * comes down along the whole move. fromSole and toSole: how high the sole is above the ground at
 * either place, which the foot settles onto the ground away from the ends (SETTLE_FRAMES).
 */
interface Move { leg: Leg; foot: number; a: number; b: number; from: Float64Array; to: Float64Array | 'track'; height: number; air: boolean; hold: boolean; fromSole: number; toSole: number }

/**
 * Steps, in place, each foot of `frames` poses (the final blend's transition, frame 0 simulation
 * 2's and frame frames - 1 the found clip's) that is on the ground at frame 0, ends farther than
 * STEP_DISTANCE from there (on the ground, or in the air on its way to the clip's next step), and
 * either stands down at the end too and never rises as high as a step in between
 * (STEP_STEPPED_HEIGHT), or slides as a planted foot farther than STEP_DISTANCE on the way:
 * such a foot slides from one place to the other (the blend spreads the root's error over
 * the transition, and the found clip may have been placed away from simulation 2's feet, e.g. out
 * of the attacker), which a viewer reads as skating. Instead the foot stays where it stood at
 * frame 0, lifts (STEP_HEIGHT at its highest), travels while in the air, and stays where it stands
 * at the last frame, by two-bone IK (ik.ts) on its leg: a stagger step. Two such feet step one
 * after the other (the one with farther to go first), each over half the transition.
 *
 * A step lifts a foot only while the other one supports the body (its sole under SUPPORT_HEIGHT).
 * Stepped alone over the whole transition under a leg that the blend has in the air (a walk's
 * swing at the impact, a spin's or a kick's leg in the found clip), the body hung with both feet
 * off a floor that simulation 2 stood on: 45 of the 96 responses of the quality grid floated by
 * more than 3 cm from this step alone. So where the other foot is in the air somewhere over the
 * transition, the feet take turns:
 * - the other foot down at frame 0: it stays where it stood while the first foot steps, over the
 *   transition's first half, then goes onto its own track over the second half;
 * - the other foot in the air at frame 0: it comes down early (by a third of the transition, or
 *   where its own track lands if sooner) on the ground under where it is at the last frame, then
 *   the first foot steps, and the other rises to its last frame's place as the feet settle (where
 *   the transition is too short for both, neither moves).
 *
 * The root and the other joints are untouched, and frames 0 and frames - 1 are not written.
 * Returns the number of feet moved.
 */
export function stepFeet(def: CharacterDefinition, poses: Float32Array, frames: number): number {
  const K = frames - 1;
  if (K < STEP_MIN_FRAMES + 1) return 0;
  const bodies = new Float32Array(frames * BODY_FRAME_STRIDE);
  computeBodyTransforms(def, poses, frames, bodies);
  const sole = (k: number, foot: number) => bodyLowestY(def, bodies, k * BODY_FRAME_STRIDE, foot);
  const place = (k: number, foot: number) => {
    const p = new Float64Array(7);
    for (let c = 0; c < 7; c++) p[c] = bodies[k * BODY_FRAME_STRIDE + foot * BODY_STRIDE + c]!;
    return p;
  };
  type Step = { leg: Leg; foot: number; d: number };
  const steps: Step[] = [];
  for (const { leg, foot } of FEET) {
    const o0 = foot * BODY_STRIDE, oK = K * BODY_FRAME_STRIDE + foot * BODY_STRIDE;
    if (!(sole(0, foot) < STEP_DOWN_HEIGHT)) continue;
    const d = Math.hypot(bodies[oK]! - bodies[o0]!, bodies[oK + 2]! - bodies[o0 + 2]!);
    if (!(d > STEP_DISTANCE)) continue;
    let high = 0;
    for (let k = 1; k < K; k++) high = Math.max(high, sole(k, foot));
    // It steps already if it goes across in the air (a walk's swing lifts the sole 11-12 cm). A foot
    // down at both ends that never rises as high slides; so does one that slides on the ground as a
    // planted foot (quality.ts footSkate, the sole's contact point: a foot rolling over its toe or
    // heel does not slide) farther than a step, however high it rises before or after, and wherever
    // it ends (a kick's blend dragged one 30 cm in 5 frames, then lifted it 5 cm; a guard stance
    // blended into a get-up slid its feet 19 and 45 cm on the floor, lifted one 10 cm in place, and
    // ended with the other in the air on its way to the clip's next step). Nor does one down at the
    // end that the blend drags across the ground from the first frame on, already moving, and lifts
    // only after (footSkate's `dragged`): a spin kick at 270 degrees dragged a standing walker's right
    // foot 40 cm in 5 frames, its sole 0.3-2.9 cm up, then the found spin raised that leg 9 cm, and
    // the left foot rose 10 cm in place and then slid 55 cm on the floor (36.5 cm of skate by the
    // quality audit; 0.2 cm stepped).
    const low = sole(K, foot) < STEP_DOWN_HEIGHT && high <= STEP_STEPPED_HEIGHT;
    if (!low && !(footSkate(def, bodies, 0, K, RECORD_RATE, [foot]) > STEP_DISTANCE) && !(sole(K, foot) < STEP_DOWN_HEIGHT && draggedAcross(def, bodies, foot, K))) continue;
    steps.push({ leg, foot, d });
  }
  if (steps.length === 0) return 0;
  steps.sort((a, b) => b.d - a.d);
  const mid = Math.round(K / 2);
  const moves: Move[] = [];
  const above = (k: number, foot: number) => Math.max(0, sole(k, foot));
  const step = (f: { leg: Leg; foot: number }, a: number, b: number): Move => ({ ...f, a, b, from: place(0, f.foot), to: place(K, f.foot), height: STEP_HEIGHT, air: false, hold: true, fromSole: above(0, f.foot), toSole: above(K, f.foot) });
  // The last step lands before the feet settle back to the found clip's last frame.
  const lastLanding = (a: number) => (K - SETTLE_FRAMES - a >= STEP_MIN_FRAMES / 2 ? K - SETTLE_FRAMES : K - 1);
  if (steps.length === 2) {
    // The foot that stays is held where it stood while the other steps, and the first is held where
    // it landed while the second steps: the order is the one whose held feet the legs reach (a
    // walker hit mid-stride cannot keep its trailing foot behind a body that goes on forward: held
    // there, the leg fell 7 cm short and lifted the foot while the front one stepped, both feet in
    // the air), else the one with the farther to go first.
    const end = lastLanding(mid);
    const shortfall = (first: Step, second: Step) =>
      holdShortfall(def, poses, second, place(0, second.foot), 1, mid) + holdShortfall(def, poses, first, place(K, first.foot), mid, end);
    if (shortfall(steps[1]!, steps[0]!) + HOLD_SLACK < shortfall(steps[0]!, steps[1]!)) steps.reverse();
    moves.push(step(steps[0]!, 1, mid), step(steps[1]!, mid, end));
  } else {
    const first = steps[0]!;
    const other = FEET.find((f) => f.foot !== first.foot)!;
    const down = (k: number) => sole(k, other.foot) < SUPPORT_HEIGHT;
    let always = true;
    for (let k = 1; k < K && always; k++) always = down(k);
    if (always) {
      moves.push(step(first, 1, lastLanding(1)));
    } else if (sole(0, other.foot) < STEP_DOWN_HEIGHT) {
      const held = place(0, other.foot);
      const travel = Math.hypot(bodies[(K - 1) * BODY_FRAME_STRIDE + other.foot * BODY_STRIDE]! - held[0]!, bodies[(K - 1) * BODY_FRAME_STRIDE + other.foot * BODY_STRIDE + 2]! - held[2]!);
      moves.push(step(first, 1, mid), { ...other, a: mid, b: K - 1, from: held, to: 'track', height: travel > STEP_DISTANCE ? STEP_HEIGHT : 0, air: false, hold: true, fromSole: above(0, other.foot), toSole: 0 });
    } else {
      let land = 1;
      while (land < K && !down(land)) land++;
      land = Math.min(land, Math.max(STEP_MIN_FRAMES / 2, Math.round(K / 3)));
      const stepEnd = lastLanding(land);
      if (stepEnd - land >= STEP_MIN_FRAMES / 2) {
        moves.push({ ...other, a: 1, b: land, from: place(0, other.foot), to: place(K, other.foot), height: 0, air: true, hold: true, fromSole: 0, toSole: above(K, other.foot) }, step(first, land, stepEnd));
      }
    }
  }
  for (const { leg, foot, a, b, from, to, height, air, hold, fromSole, toSole } of moves) {
    if (b - a < STEP_MIN_FRAMES / 2 && !air) continue;
    for (let k = 1; k < K; k++) {
      if (k < a && !hold) continue;
      const u = k <= a ? 0 : k >= b ? 1 : (k - a) / (b - a);
      if (to === 'track' && u === 1) break;
      for (let c = 0; c < 7; c++) _p0[c] = from[c]!;
      if (to === 'track') for (let c = 0; c < 7; c++) _p1[c] = bodies[k * BODY_FRAME_STRIDE + foot * BODY_STRIDE + c]!;
      else _p1.set(to);
      if (_p0[3]! * _p1[3]! + _p0[4]! * _p1[4]! + _p0[5]! * _p1[5]! + _p0[6]! * _p1[6]! < 0) for (let c = 3; c < 7; c++) _p1[c] = -_p1[c]!;
      // Up first, across while in the air, down last; a foot already in the air goes across over the
      // first three quarters of the move and down over the last three, so it lands where it stays.
      const x = air ? Math.min(1, u / 0.75) : Math.min(1, Math.max(0, (u - 0.25) / 0.5)), g = x * x * (3 - 2 * x);
      const v = air ? Math.max(0, (u - 0.25) / 0.75) : x, gy = v * v * (3 - 2 * v);
      const lift = k > a && k < b ? height * Math.min(1, 3 * Math.min(u, 1 - u)) : 0;
      for (let c = 0; c < 3; c += 2) _target[c] = (1 - g) * _p0[c]! + g * _p1[c]!;
      _target[1] = (1 - gy) * _p0[1]! + gy * _p1[1]!;
      // Settled onto the ground away from the ends, where the first and the last frame hold it a little above.
      const e = Math.min(1, k / SETTLE_FRAMES, (K - k) / SETTLE_FRAMES);
      _target[1]! += lift - ((1 - gy) * fromSole + gy * toSole) * e * e * (3 - 2 * e);
      quatSlerp(_p0, 3, _p1, 3, g, _rot, 0);
      twoBoneIk(def, poses, k * POSE_STRIDE, leg, _target, 0, _rot, 0);
    }
  }
  return moves.length;
}

/**
 * Whether the blend drags a foot across the ground over frames 0..K rather than stepping: its slide
 * on the ground (footSkate, counted from any speed) is longer than STEP_DISTANCE and than a third
 * of its whole path. (A walk's swing foot slides a few centimetres as its heel lands, at the end of
 * a path through the air many times as long; a spin kick's blend at 90 degrees on a walker slid its
 * left foot 15 cm on the floor and then carried it 15 cm through the air, 17.6 cm of skate by the
 * quality audit. With half the path, that one stayed; with no share at all, the quality grid's
 * departure and friction rules each failed once more.)
 */
function draggedAcross(def: CharacterDefinition, bodies: Float32Array, foot: number, K: number): boolean {
  const slide = footSkate(def, bodies, 0, K, RECORD_RATE, [foot], true);
  if (!(slide > STEP_DISTANCE)) return false;
  let path = 0;
  for (let k = 1; k <= K; k++) {
    const a = (k - 1) * BODY_FRAME_STRIDE + foot * BODY_STRIDE, b = a + BODY_FRAME_STRIDE;
    path += Math.hypot(bodies[b]! - bodies[a]!, bodies[b + 2]! - bodies[a + 2]!);
  }
  return slide > path / 3;
}

/** A held foot's leg may fall this much shorter over a step than the other's before the other foot steps first, metres. */
const HOLD_SLACK = 0.01;
const _hold = new Float32Array(POSE_STRIDE);

/** How far `f`'s leg falls short of holding its foot at `at` (the foot's place), summed over frames from .. to - 1, metres. */
function holdShortfall(def: CharacterDefinition, poses: Float32Array, f: { leg: Leg }, at: Float64Array, from: number, to: number): number {
  let short = 0;
  for (let k = from; k < to; k++) {
    _hold.set(poses.subarray(k * POSE_STRIDE, (k + 1) * POSE_STRIDE));
    const d = twoBoneIk(def, _hold, 0, f.leg, at);
    if (Number.isFinite(d)) short += d;
  }
  return short;
}

/** A foot that moves less than this a frame may be brought down to stand, metres (0.24 m/s at 60 fps, under the audit's planted speed). */
const STAND_STEP = 0.004;

/**
 * Brings, in place, a foot down to the ground by two-bone IK wherever simulation 2 (`sim`, the same
 * frames) stands on the ground while every body of `poses` is above SUPPORT_HEIGHT (both feet in
 * the air: the found clip's hop or a dance's step mixed into a body the physics keeps standing),
 * the lower foot of the frame if it hardly moves there (STAND_STEP; a foot sweeping through stays
 * in the air rather than skate), and the body with it where that leg is too short to reach (by
 * what it falls short). Each pull, and the body's, is the smallest envelope over the frames' needs
 * that changes by at most SWING_LIFT_RATE a frame and is zero at both ends, so frames 0 and
 * frames - 1 are not written. Returns the largest pull of a foot, metres.
 */
export function standOnGround(def: CharacterDefinition, poses: Float32Array, frames: number, sim: Float32Array): number {
  if (frames < 3) return 0;
  const pb = new Float32Array(frames * BODY_FRAME_STRIDE);
  const sb = new Float32Array(frames * BODY_FRAME_STRIDE);
  computeBodyTransforms(def, poses, frames, pb);
  computeBodyTransforms(def, sim, frames, sb);
  const need = [new Float64Array(frames), new Float64Array(frames)];
  let any = false;
  for (let k = 1; k < frames - 1; k++) {
    const o = k * BODY_FRAME_STRIDE;
    if (!(frameLowestY(def, sb, o) < STANDS_ON_GROUND) || !(frameLowestY(def, pb, o) > SUPPORT_HEIGHT)) continue;
    const h0 = bodyLowestY(def, pb, o, FEET[0]!.foot), h1 = bodyLowestY(def, pb, o, FEET[1]!.foot);
    const f = h0 <= h1 ? 0 : 1;
    const a = (k - 1) * BODY_FRAME_STRIDE + FEET[f]!.foot * BODY_STRIDE, b = (k + 1) * BODY_FRAME_STRIDE + FEET[f]!.foot * BODY_STRIDE;
    if (!(Math.hypot(pb[b]! - pb[a]!, pb[b + 2]! - pb[a + 2]!) < 2 * STAND_STEP)) continue;
    need[f]![k] = Math.min(h0, h1) - SUPPORT_HEIGHT / 2;
    any = true;
  }
  if (!any) return 0;
  let most = 0;
  // Where the leg is too short to reach the floor (straight under a high pelvis), the body comes
  // down by what it falls short (the other foot is in the air, so nothing is pushed into the floor).
  const short = new Float64Array(frames);
  for (let f = 0; f < 2; f++) {
    const { leg, foot } = FEET[f]!;
    for (let k = 1; k < frames - 1; k++) {
      const l = rateEnvelope(need[f]!, frames, k);
      if (!(l > 0)) continue;
      const o = k * BODY_FRAME_STRIDE + foot * BODY_STRIDE;
      _target[0] = pb[o]!;
      _target[1] = pb[o + 1]! - l;
      _target[2] = pb[o + 2]!;
      const s = twoBoneIk(def, poses, k * POSE_STRIDE, leg, _target);
      if (need[f]![k]! > 0 && s > 0) short[k] = Math.max(short[k]!, s);
      most = Math.max(most, l);
    }
  }
  for (let k = 1; k < frames - 1; k++) {
    const d = rateEnvelope(short, frames, k);
    if (d > 0) poses[k * POSE_STRIDE + 1]! -= d;
  }
  return most;
}

/**
 * Lowers, in place, the whole body of `poses` (the final blend's transition) wherever simulation 2
 * (`sim`, the same frames) lies or stands on the ground and the blend holds every body above it:
 * the posture the blend mixes from the two (a stride's legs under a pelvis the root's error keeps
 * high, a held foot its leg cannot reach, a foot lifted to the clip's swing) hangs in the air where
 * the physics had weight on the floor. The drop is the smallest envelope over those frames' gaps
 * that changes by at most SWING_LIFT_RATE a frame and is zero at both ends (frames 0 and frames - 1
 * are not written), under the largest such profile that never takes the body's lowest point below
 * the ground (where the two meet, the body floats a little rather than jolt). `prior`: the drop an
 * earlier call made (its return), which the rate bounds together with this one's (two calls each
 * at the full rate dropped a runner 9 cm in one frame). Returns the drop so far, per frame, metres.
 */
export function settleOnGround(def: CharacterDefinition, poses: Float32Array, frames: number, sim: Float32Array, prior?: Float64Array): Float64Array {
  const total = prior ? prior.slice() : new Float64Array(frames);
  if (frames < 3) return total;
  const pb = new Float32Array(frames * BODY_FRAME_STRIDE);
  const sb = new Float32Array(frames * BODY_FRAME_STRIDE);
  computeBodyTransforms(def, poses, frames, pb);
  computeBodyTransforms(def, sim, frames, sb);
  const need = new Float64Array(frames), low = new Float64Array(frames);
  let any = false;
  for (let k = 1; k < frames - 1; k++) {
    const o = k * BODY_FRAME_STRIDE;
    low[k] = frameLowestY(def, pb, o);
    const s = frameLowestY(def, sb, o);
    if (!(s < STANDS_ON_GROUND) || !(low[k]! > Math.max(0, s))) continue;
    // The whole drop this frame needs, counting what the earlier call took.
    need[k] = total[k]! + low[k]! - Math.max(0, s);
    any = true;
  }
  if (!any) return total;
  // Below the floor nowhere, and as smooth as the need: the largest profile under every frame's
  // room (its lowest point's height) that changes by at most SWING_LIFT_RATE a frame.
  const room = new Float64Array(frames);
  for (let k = 1; k < frames - 1; k++) {
    let r = Infinity;
    for (let j = 1; j < frames - 1; j++) r = Math.min(r, Math.max(0, low[j]!) + SWING_LIFT_RATE * Math.abs(j - k));
    room[k] = r;
  }
  for (let k = 1; k < frames - 1; k++) {
    const d = Math.min(rateEnvelope(need, frames, k) - total[k]!, room[k]!);
    if (d > 0) {
      poses[k * POSE_STRIDE + 1]! -= d;
      total[k]! += d;
    }
  }
  return total;
}
