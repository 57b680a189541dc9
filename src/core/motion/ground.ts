/**
 * The ground under a retargeted clip: where each body's shape reaches lowest, and the import's
 * ground contact (keepGroundContact).
 *
 * A rotation-only retarget keeps the source's joint angles on Burst's own bone lengths and body
 * shapes, so what touched the floor in the source may sink into it or float above it in Burst's
 * character: an actor lying on its side puts a longer arm 20 cm into the floor, a thicker actor's
 * fall ends with Burst's slimmer trunk lying 8-12 cm above it. Real sources sink as well (the
 * shared Reallusion falls take the source's own hand 18 cm below its floor). keepGroundContact
 * mends the frames (continuous motion stays continuous):
 *   1. Height: the root is raised until no body but the arms is below the ground, and, while the
 *      pelvis is down (lying, sitting, kneeling: less than ON_FLOOR_HEIGHT above the lowest body,
 *      fully below ON_FLOOR_FULL) and near the ground (FLOAT_NEAR, FLOAT_FAR), lowered until the
 *      lowest body, arms included, touches it; any frame hovering a few centimetres (HOVER_NEAR,
 *      HOVER_FAR) likewise. The lowering changes at most at LOWER_RATE and never sinks a
 *      frame. Other frames, standing or in the air, are only ever raised.
 *   2. Arms: an arm still reaching into the ground is turned up at the shoulder, about the
 *      horizontal axis across the shoulder-to-hand line, until its lowest point touches the ground
 *      (the elbow and wrist keep their angles).
 *   3. What an arm cannot leave that way (the shoulder itself low, under a body lying on its
 *      side) raises the root the rest.
 * Units: metres; Y up, the ground at y = 0.
 */
import { BODY_COUNT, BODY_FRAME_STRIDE, BODY_STRIDE, POSE_JOINT_ROT, POSE_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import { computeBodyTransforms } from './fk.ts';
import { quatFromAxisAngle, quatMul, quatMulConjA, quatNormalize } from './quat.ts';

/** Lowest point (metres, y) of body b's shape in one frame of body transforms at offset o. */
export function bodyLowestY(def: CharacterDefinition, bodies: ArrayLike<number>, o: number, b: number): number {
  const t = o + b * BODY_STRIDE;
  const qx = bodies[t + 3]!, qy = bodies[t + 4]!, qz = bodies[t + 5]!, qw = bodies[t + 6]!;
  // The world y of a body-frame vector v is row 1 of R(q) . v.
  const r0 = 2 * (qx * qy + qw * qz), r1 = 1 - 2 * (qx * qx + qz * qz), r2 = 2 * (qy * qz - qw * qx);
  const s = def.bodies[b]!.shape;
  const cy = bodies[t + 1]! + r0 * s.center[0] + r1 * s.center[1] + r2 * s.center[2];
  if (s.kind === 'capsule') {
    const ry = s.axis === 'x' ? r0 : s.axis === 'y' ? r1 : r2;
    return cy - Math.abs(ry) * s.halfLength - s.radius;
  }
  const h = s.halfExtents;
  return cy - Math.abs(r0) * h[0] - Math.abs(r1) * h[1] - Math.abs(r2) * h[2];
}

/** Lowest point of any body in one frame of body transforms. */
export function frameLowestY(def: CharacterDefinition, bodies: ArrayLike<number>, o: number): number {
  let low = Infinity;
  for (let b = 0; b < BODY_COUNT; b++) low = Math.min(low, bodyLowestY(def, bodies, o, b));
  return low;
}

/** The pelvis less than this above the lowest body (metres) counts as down on the floor, in part ... */
export const ON_FLOOR_HEIGHT = 0.5;
/** ... and fully below this: the lowest body is then brought down onto the ground. */
export const ON_FLOOR_FULL = 0.3;
/** A body down but higher than this over the ground is lowered onto it, in part (to none at FLOAT_FAR): higher, it is in the air. Metres. */
export const FLOAT_NEAR = 0.15;
export const FLOAT_FAR = 0.25;
/** Any body this close over the ground is lowered onto it, in part to none at HOVER_FAR (metres): a hover, not a jump. */
export const HOVER_NEAR = 0.02;
export const HOVER_FAR = 0.04;
/** The lowering onto the ground changes by at most this much per second (m/s). */
export const LOWER_RATE = 0.5;

/** Upper arm, forearm and hand of each arm (layout.ts bodies); the upper arm's joint is the shoulder. */
const ARMS: readonly (readonly [number, number, number])[] = [[4, 5, 6], [7, 8, 9]];
const IS_ARM = new Set(ARMS.flat());
/** The arms hang from the chest. */
const CHEST = 2;

export interface GroundContactReport {
  /** Frames whose root was raised, and the largest raise (metres). */
  raised: number;
  maxRaise: number;
  /** Frames whose root was lowered onto the ground, and the largest lowering (metres). */
  lowered: number;
  maxLower: number;
  /** Arm fixes (frames times arms) and the largest shoulder turn (radians). */
  arms: number;
  maxArmTurn: number;
  /** The deepest any body still goes below the ground afterwards (metres; 0 when none does). */
  deepest: number;
}

const _b = new Float64Array(BODY_FRAME_STRIDE);
const _q = new Float64Array(16);

/** 1 up to `full`, 0 from `none` on, linear between. */
function ramp(x: number, full: number, none: number): number {
  return x <= full ? 1 : x >= none ? 0 : (none - x) / (none - full);
}

function lowestOf(def: CharacterDefinition, bodies: Float64Array, which: (b: number) => boolean): number {
  let low = Infinity;
  for (let b = 0; b < BODY_COUNT; b++) if (which(b)) low = Math.min(low, bodyLowestY(def, bodies, 0, b));
  return low;
}

function armLowest(def: CharacterDefinition, bodies: Float64Array, arm: readonly number[]): number {
  return Math.min(bodyLowestY(def, bodies, 0, arm[0]!), bodyLowestY(def, bodies, 0, arm[1]!), bodyLowestY(def, bodies, 0, arm[2]!));
}

/**
 * Mends the ground contact of frameCount poses in place (see the file comment); returns what it
 * changed. A frame whose bodies neither sink nor, lying down, float is left bit for bit as it was.
 */
export function keepGroundContact(def: CharacterDefinition, poses: Float32Array, frameCount: number, fps: number): GroundContactReport {
  const rep: GroundContactReport = { raised: 0, maxRaise: 0, lowered: 0, maxLower: 0, arms: 0, maxArmTurn: 0, deepest: 0 };
  const pose = new Float64Array(POSE_STRIDE);
  const notArm = (b: number) => !IS_ARM.has(b);
  // The lowering each frame wants while down (the lowest body, arms included, onto the ground).
  const want = new Float64Array(frameCount), clear = new Float64Array(frameCount);
  for (let f = 0; f < frameCount; f++) {
    computeBodyTransforms(def, poses, 1, _b, f * POSE_STRIDE);
    const lowAll = lowestOf(def, _b, () => true);
    // The pelvis's height over the lowest body: whether the body is down, however it floats.
    const pelvis = poses[f * POSE_STRIDE + 1]! - lowAll;
    const down = ramp(pelvis, ON_FLOOR_FULL, ON_FLOOR_HEIGHT);
    clear[f] = Math.max(0, lowAll);
    // Only a body near the ground is brought onto it: one lying flat higher up is in the air (a
    // dive). Standing, only a hover of a few centimetres is (feet on a retargeted leg a little off).
    const near = ramp(clear[f]!, FLOAT_NEAR, FLOAT_FAR);
    const hover = ramp(clear[f]!, HOVER_NEAR, HOVER_FAR);
    want[f] = Math.max(down * near, hover) * clear[f]!;
  }
  // Rate-limited both ways (a forward and a backward pass of min): the lowering changes by at most
  // LOWER_RATE, so it never adds a jerk to the motion; taking the min only ever lowers less.
  const lower = want.slice();
  const step = LOWER_RATE / fps;
  for (let f = 1; f < frameCount; f++) lower[f] = Math.min(lower[f]!, lower[f - 1]! + step);
  for (let f = frameCount - 2; f >= 0; f--) lower[f] = Math.min(lower[f]!, lower[f + 1]! + step);
  for (let f = 0; f < frameCount; f++) {
    const o = f * POSE_STRIDE;
    for (let k = 0; k < POSE_STRIDE; k++) pose[k] = poses[o + k]!;
    computeBodyTransforms(def, pose, 1, _b);
    // 1. Height: out of the ground (all but the arms), or down onto it.
    const low = lowestOf(def, _b, notArm);
    const dy = low < 0 ? -low : -lower[f]!;
    let changed = false;
    if (dy !== 0) {
      pose[1] = pose[1]! + dy;
      computeBodyTransforms(def, pose, 1, _b);
      changed = true;
      if (dy > 0) {
        rep.raised++;
        rep.maxRaise = Math.max(rep.maxRaise, dy);
      } else {
        rep.lowered++;
        rep.maxLower = Math.max(rep.maxLower, -dy);
      }
    }
    // 2. Arms.
    for (const arm of ARMS) {
      if (!(armLowest(def, _b, arm) < 0)) continue;
      const turn = liftArm(def, pose, arm);
      if (turn > 0) {
        changed = true;
        rep.arms++;
        rep.maxArmTurn = Math.max(rep.maxArmTurn, turn);
        computeBodyTransforms(def, pose, 1, _b);
      }
    }
    // 3. What an arm could not leave (a shoulder low under a body lying on its side) raises the root.
    const rest = lowestOf(def, _b, () => true);
    if (rest < 0) {
      pose[1] = pose[1]! - rest;
      computeBodyTransforms(def, pose, 1, _b);
      changed = true;
      rep.raised++;
      rep.maxRaise = Math.max(rep.maxRaise, Math.max(0, dy) - rest);
    }
    rep.deepest = Math.max(rep.deepest, -Math.min(0, lowestOf(def, _b, () => true)));
    if (changed) for (let k = 0; k < POSE_STRIDE; k++) poses[o + k] = pose[k]!;
  }
  return rep;
}

/**
 * Turns the arm (upper arm, forearm, hand) up at the shoulder until its lowest point is on the
 * ground: about the horizontal axis k = (shoulder-to-hand) x up, which moves the hand up and
 * toward the vertical through the shoulder.
 * Writes the shoulder joint's rotation into `pose`; returns the angle (0: nothing to do).
 * Bisection below the best of the 5-degree steps up to a right angle.
 */
function liftArm(def: CharacterDefinition, pose: Float64Array, arm: readonly number[]): number {
  const [u, , h] = arm as [number, number, number];
  computeBodyTransforms(def, pose, 1, _b);
  const sx = _b[u * BODY_STRIDE]!, sz = _b[u * BODY_STRIDE + 2]!;
  const dx = _b[h * BODY_STRIDE]! - sx, dz = _b[h * BODY_STRIDE + 2]! - sz;
  // k = d x (0, 1, 0) = (-dz, 0, dx): horizontal, across the arm.
  let kx = -dz, kz = dx;
  let kl = Math.sqrt(kx * kx + kz * kz);
  if (kl < 1e-6) {
    // The arm points straight down: turn it about the chest's sideways axis (its local x).
    const t = CHEST * BODY_STRIDE;
    const qx = _b[t + 3]!, qy = _b[t + 4]!, qz = _b[t + 5]!, qw = _b[t + 6]!;
    kx = 1 - 2 * (qy * qy + qz * qz);
    kz = 2 * (qx * qz - qw * qy);
    kl = Math.sqrt(kx * kx + kz * kz);
    if (kl < 1e-6) return 0;
  }
  kx /= kl;
  kz /= kl;
  const j = POSE_JOINT_ROT + 4 * (u - 1);
  // The chest's world rotation and the upper arm's, from the untouched pose.
  const cq = CHEST * BODY_STRIDE + 3, uq = u * BODY_STRIDE + 3;
  for (let c = 0; c < 4; c++) {
    _q[c] = _b[cq + c]!;
    _q[4 + c] = _b[uq + c]!;
  }
  const joint0 = [pose[j]!, pose[j + 1]!, pose[j + 2]!, pose[j + 3]!];
  const at = (angle: number): number => {
    // New upper-arm world rotation R(k, angle) * W_u; the joint is conj(W_chest) * that.
    quatFromAxisAngle(kx, 0, kz, angle, _q, 8);
    quatMul(_q, 8, _q, 4, _q, 12);
    quatMulConjA(_q, 0, _q, 12, pose, j);
    quatNormalize(pose, j);
    // Same hemisphere as the joint it replaces.
    if (pose[j]! * joint0[0]! + pose[j + 1]! * joint0[1]! + pose[j + 2]! * joint0[2]! + pose[j + 3]! * joint0[3]! < 0) {
      for (let c = 0; c < 4; c++) pose[j + c] = -pose[j + c]!;
    }
    computeBodyTransforms(def, pose, 1, _b);
    return armLowest(def, _b, arm);
  };
  // The turn (up to a right angle, in steps of 5 degrees) that lifts the arm most; if even that
  // leaves it in the ground (the shoulder itself is low), it is the answer and the root rises the
  // rest. Otherwise the least turn that touches, by bisection below it.
  let best = 0, bestLow = -Infinity;
  for (let i = 1; i <= 18; i++) {
    const l = at((i * Math.PI) / 36);
    if (l > bestLow) {
      bestLow = l;
      best = (i * Math.PI) / 36;
    }
    if (l >= 0) break;
  }
  if (bestLow < 0) {
    at(best);
    return best;
  }
  let lo = 0, hi = best;
  for (let i = 0; i < 30; i++) {
    const mid = (lo + hi) / 2;
    if (at(mid) < 0) lo = mid;
    else hi = mid;
  }
  at(hi);
  return hi;
}
