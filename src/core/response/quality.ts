/**
 * Quality figures of a response result (computed on every result), from the output frames alone:
 * the two seams as a viewer sees them, the peak joint and root speeds of the transition, how deep
 * either character goes into the ground or into the other, foot skate, the centre-of-mass shift,
 * whether the recipient fell and how long the active controller had.
 */
import { BODY_COUNT, BODY_FRAME_STRIDE, BODY_STRIDE, JOINT_COUNT, POSE_JOINT_ROT, POSE_ROOT_ROT, POSE_STRIDE, SUPPORT_BODIES } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import { centreOfMass, computeBodyTransforms } from '../motion/fk.ts';
import { quatAngleBetween, quatMulConjA, quatToRotationVector, type Num } from '../motion/quat.ts';
import { capsuleProxies, deepestOverlap, worldSegments } from './proxies.ts';
import { FELL_PELVIS_HEIGHT, type Quality, type SpliceQuality } from './types.ts';

const RAD2DEG = 180 / Math.PI;

/** A foot counts as planted while its sole is within this height of the ground, metres. */
export const PLANTED_HEIGHT = 0.025;
/**
 * ... or while its sole is within PLANTED_LOW_HEIGHT of the ground and its origin (the ankle) moves
 * horizontally slower than PLANTED_SPEED: a foot resting a few centimetres up (a lifted blend frame,
 * a clip that hovers) still sticks to the floor for a viewer. Metres, m/s.
 */
export const PLANTED_LOW_HEIGHT = 0.05;
export const PLANTED_SPEED = 0.25;

/** The rotations a pose holds: the root (q = 0) then each joint; offset of rotation q in a pose. */
const ROTATIONS = JOINT_COUNT + 1;
const rotationAt = (q: number): number => (q === 0 ? POSE_ROOT_ROT : POSE_JOINT_ROT + 4 * (q - 1));

/** Worst rotation difference (degrees) over the root and every joint between two poses. */
export function poseErrorDeg(a: ArrayLike<number>, ao: number, b: ArrayLike<number>, bo: number): number {
  let worst = quatAngleBetween(a as Num, ao + POSE_ROOT_ROT, b as Num, bo + POSE_ROOT_ROT);
  for (let j = 0; j < JOINT_COUNT; j++) {
    const q = POSE_JOINT_ROT + 4 * j;
    worst = Math.max(worst, quatAngleBetween(a as Num, ao + q, b as Num, bo + q));
  }
  return worst * RAD2DEG;
}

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

/**
 * Largest horizontal slide (metres) of a planted foot over frames [from, to] of body transforms: a
 * foot is planted over a frame step when its sole is below PLANTED_HEIGHT in both frames, or below
 * PLANTED_LOW_HEIGHT in both and its origin moves slower than PLANTED_SPEED (horizontally, `fps`
 * frames a second). Each planted interval measures the farthest its origin gets, horizontally, from
 * where the interval began (a slide a viewer sees, not the path length of millimetre jitter).
 */
export function footSkate(def: CharacterDefinition, bodies: Float32Array, from: number, to: number, fps = 60): number {
  let worst = 0;
  for (const foot of SUPPORT_BODIES) {
    let planted = false, x0 = 0, z0 = 0;
    for (let k = from + 1; k <= to; k++) {
      const a = (k - 1) * BODY_FRAME_STRIDE, b = k * BODY_FRAME_STRIDE;
      const p = a + foot * BODY_STRIDE, q = b + foot * BODY_STRIDE;
      const ya = bodyLowestY(def, bodies, a, foot), yb = bodyLowestY(def, bodies, b, foot);
      const step = Math.hypot(bodies[q]! - bodies[p]!, bodies[q + 2]! - bodies[p + 2]!);
      const down = (ya < PLANTED_HEIGHT && yb < PLANTED_HEIGHT) ||
        (ya < PLANTED_LOW_HEIGHT && yb < PLANTED_LOW_HEIGHT && step * fps < PLANTED_SPEED);
      if (!down) {
        planted = false;
        continue;
      }
      if (!planted) {
        planted = true;
        x0 = bodies[p]!;
        z0 = bodies[p + 2]!;
      }
      worst = Math.max(worst, Math.hypot(bodies[q]! - x0, bodies[q + 2]! - z0));
    }
  }
  return worst;
}

const _dq = new Float64Array(4);
const _w0 = new Float64Array(3);
const _w1 = new Float64Array(3);

/** Worst rotation angle (radians, 0..pi, the short arc) over the root and every joint between poses at offsets a and b. */
export function poseStepAngle(poses: Num, a: number, b: number): number {
  let worst = 0;
  for (let q = 0; q < ROTATIONS; q++) worst = Math.max(worst, quatAngleBetween(poses, a + rotationAt(q), poses, b + rotationAt(q)));
  return worst;
}

/**
 * Worst change of angular velocity (rad/s) at frame i over the root and every joint: the rotation
 * vector of the step i-1 to i against that of the step i to i+1, each in its first frame's
 * rotation, times fps. Needs frames i - 1 and i + 1.
 */
export function rotationVelocityJump(poses: Num, i: number, fps: number): number {
  const a = (i - 1) * POSE_STRIDE, b = i * POSE_STRIDE, c = (i + 1) * POSE_STRIDE;
  let worst = 0;
  for (let q = 0; q < ROTATIONS; q++) {
    const r = rotationAt(q);
    quatMulConjA(poses, a + r, poses, b + r, _dq, 0);
    quatToRotationVector(_dq, 0, _w0, 0);
    quatMulConjA(poses, b + r, poses, c + r, _dq, 0);
    quatToRotationVector(_dq, 0, _w1, 0);
    worst = Math.max(worst, Math.hypot(_w1[0]! - _w0[0]!, _w1[1]! - _w0[1]!, _w1[2]! - _w0[2]!) * fps);
  }
  return worst;
}

/** Change of the root's linear velocity at frame i (m/s): step i to i+1 against step i-1 to i, times fps. */
export function rootVelocityJumpAt(poses: Num, i: number, fps: number): number {
  const a = (i - 1) * POSE_STRIDE, b = i * POSE_STRIDE, c = (i + 1) * POSE_STRIDE;
  let s = 0;
  for (let k = 0; k < 3; k++) s += (poses[c + k]! - 2 * poses[b + k]! + poses[a + k]!) ** 2;
  return Math.sqrt(s) * fps;
}

/**
 * The seam between frames a and a + 1 of `poses` (frames frames, fps), as a viewer sees it: the
 * worst root or joint rotation change across it (degrees), and the worst jump of the root's linear
 * velocity (m/s) and of any rotation's angular velocity (rad/s) at either of the two frames. A
 * figure is null where the frames it needs are missing (a seam at the first or last frame).
 */
export function seamAcross(poses: Float32Array, frames: number, a: number, fps: number): SpliceQuality {
  if (a < 0 || a + 1 >= frames) return { poseDeg: null, rootVelocityJump: null, jointSpeedJump: null };
  let root: number | null = null, joint: number | null = null;
  for (const i of [a, a + 1]) {
    if (i < 1 || i + 1 >= frames) continue;
    root = Math.max(root ?? 0, rootVelocityJumpAt(poses, i, fps));
    joint = Math.max(joint ?? 0, rotationVelocityJump(poses, i, fps));
  }
  return { poseDeg: poseStepAngle(poses, a * POSE_STRIDE, (a + 1) * POSE_STRIDE) * RAD2DEG, rootVelocityJump: root, jointSpeedJump: joint };
}

/**
 * Peak speeds over the frame steps k to k + 1 for k in [from, to): the worst root or joint rotation
 * angle per step times fps (rad/s), and the root's displacement per step times fps (m/s).
 */
export function peakSpeeds(poses: Num, from: number, to: number, fps: number): { joint: number; root: number } {
  let joint = 0, root = 0;
  for (let k = Math.max(0, from); k < to; k++) {
    const a = k * POSE_STRIDE, b = a + POSE_STRIDE;
    joint = Math.max(joint, poseStepAngle(poses, a, b) * fps);
    root = Math.max(root, Math.hypot(poses[b]! - poses[a]!, poses[b + 1]! - poses[a + 1]!, poses[b + 2]! - poses[a + 2]!) * fps);
  }
  return { joint, root };
}

/** Deepest any body of `frames` frames of body transforms goes below y = 0, metres (0 if none). */
export function groundPenetration(def: CharacterDefinition, bodies: ArrayLike<number>, frames: number): number {
  let low = 0;
  for (let k = 0; k < frames; k++) low = Math.min(low, frameLowestY(def, bodies, k * BODY_FRAME_STRIDE));
  return -low;
}

/**
 * Deepest interpenetration (metres, 0 if none) of any capsule proxy (proxies.ts) of character A with
 * any of character B, over `frames` frames of both characters' body transforms.
 */
export function characterPenetration(def: CharacterDefinition, bodiesA: ArrayLike<number>, bodiesB: ArrayLike<number>, frames: number): number {
  const proxies = capsuleProxies(def);
  const segA = new Float64Array(6 * BODY_COUNT), segB = new Float64Array(6 * BODY_COUNT);
  let deepest = 0;
  for (let k = 0; k < frames; k++) {
    worldSegments(proxies, bodiesA, k * BODY_FRAME_STRIDE, segA);
    worldSegments(proxies, bodiesB, k * BODY_FRAME_STRIDE, segB);
    deepest = Math.max(deepest, deepestOverlap(proxies, segA, segB).depth);
  }
  return deepest;
}

/** What measureResponseQuality reads: the output frames of both characters and where the transition lies in them. */
export interface QualityInput {
  /** The recipient's frames: frames * POSE_STRIDE floats (layout.ts), world, at fps. */
  recipientPoses: Float32Array;
  /** The attacker's frames, as many as the recipient's. */
  attackerPoses: Float32Array;
  /** Frames per second of both tracks. */
  fps: number;
  /** The transition's first and last frame indices (the last is the first frame of the found clip). */
  t0: number;
  t1: number;
  /** The reaction delay, seconds. */
  delay: number;
  /** The recipient's body transforms (frames * BODY_FRAME_STRIDE floats), if already computed. */
  recipientBodies?: Float32Array;
}

/**
 * All quality figures of a response, from its output frames only (see Quality in types.ts for each
 * figure and its units). The splice-in is the seam between frames t0 - 1 and t0, the splice-out
 * the one between t1 and t1 + 1; the peak speeds cover the steps from t0 to t1 + 1; ground and
 * character penetration cover every frame of both characters; foot skate frames [t0, t1]; fell
 * every frame from t0 on.
 */
export function measureResponseQuality(def: CharacterDefinition, input: QualityInput): Quality {
  const { recipientPoses: rp, attackerPoses: ap, fps, t0, t1, delay } = input;
  const n = rp.length / POSE_STRIDE;
  if (!Number.isInteger(n) || ap.length !== rp.length) {
    throw new Error(`Burst.Quality: expected two tracks of whole frames of equal length, got ${rp.length} and ${ap.length} floats (POSE_STRIDE ${POSE_STRIDE})`);
  }
  if (!(Number.isInteger(t0) && Number.isInteger(t1) && t0 >= 0 && t0 <= t1 && t1 < n)) {
    throw new Error(`Burst.Quality: transition frames [${t0}, ${t1}] are not inside the ${n} frames`);
  }
  let rb = input.recipientBodies;
  if (!rb) {
    rb = new Float32Array(n * BODY_FRAME_STRIDE);
    computeBodyTransforms(def, rp, n, rb);
  }
  const ab = new Float32Array(n * BODY_FRAME_STRIDE);
  computeBodyTransforms(def, ap, n, ab);
  const peak = peakSpeeds(rp, t0, Math.min(t1 + 1, n - 1), fps);
  const c0 = [0, 0, 0], c1 = [0, 0, 0];
  centreOfMass(def, rb, c0, t0 * BODY_FRAME_STRIDE);
  centreOfMass(def, rb, c1, t1 * BODY_FRAME_STRIDE);
  let fell = false;
  for (let k = t0; k < n && !fell; k++) fell = rb[k * BODY_FRAME_STRIDE + 1]! < FELL_PELVIS_HEIGHT;
  return {
    spliceIn: seamAcross(rp, n, t0 - 1, fps),
    spliceOut: seamAcross(rp, n, t1, fps),
    peakJointSpeed: peak.joint,
    peakRootSpeed: peak.root,
    characterPenetrationCm: characterPenetration(def, rb, ab, n) * 100,
    groundPenetrationCm: Math.max(groundPenetration(def, rb, n), groundPenetration(def, ab, n)) * 100,
    footSkateCm: footSkate(def, rb, t0, t1, fps) * 100,
    comShift: [c1[0]! - c0[0]!, c1[1]! - c0[1]!, c1[2]! - c0[2]!],
    fell,
    activeTime: (t1 - t0) / fps - delay,
  };
}

/**
 * measureQuality's seam at frame `i` of `poses` (fps): the pose error against `reference` (the pose
 * the source motion has there), the jump between the root velocity into frame i and out of it
 * (m/s), and jointSpeedJump as seamAcross measures it at frame i.
 * @deprecated compares against the frames the blend copied (always 0 at the splice-out); use seamAcross.
 */
export function seamQuality(poses: Float32Array, i: number, fps: number, reference: Float32Array, refOffset: number): SpliceQuality {
  const n = poses.length / POSE_STRIDE;
  const poseDeg = poseErrorDeg(poses, i * POSE_STRIDE, reference, refOffset);
  let rootVelocityJump = 0;
  if (i >= 1 && i + 1 < n) {
    const a = (i - 1) * POSE_STRIDE, b = i * POSE_STRIDE, c = (i + 1) * POSE_STRIDE;
    let s = 0;
    for (let k = 0; k < 3; k++) {
      const vin = (poses[b + k]! - poses[a + k]!) * fps;
      const vout = (poses[c + k]! - poses[b + k]!) * fps;
      s += (vout - vin) ** 2;
    }
    rootVelocityJump = Math.sqrt(s);
  }
  return { poseDeg, rootVelocityJump, jointSpeedJump: i >= 1 && i + 1 < n ? rotationVelocityJump(poses, i, fps) : null };
}

/**
 * The quality figures of a recipient track alone, as the pipeline computed them before
 * measureResponseQuality. `bodies` are the track's body transforms (one frame per pose), the
 * transition spans frames [t0, t1], `clipStart` holds the pose the source motion has at t0 (the
 * recipient's clip at the impact) and `clipEnd` the found clip's frame at t1. Without the attacker
 * and the delay, characterPenetrationCm is NaN and activeTime is the whole transition; the seams'
 * poseDeg and rootVelocityJump keep seamQuality's meaning, and maxPenetrationCm is filled.
 * @deprecated use measureResponseQuality.
 */
export function measureQuality(
  def: CharacterDefinition,
  poses: Float32Array,
  bodies: Float32Array,
  fps: number,
  t0: number,
  t1: number,
  clipStart: Float32Array,
  clipEnd: Float32Array,
): Quality {
  const n = poses.length / POSE_STRIDE;
  let low = Infinity;
  for (let k = t0; k <= t1; k++) low = Math.min(low, frameLowestY(def, bodies, k * BODY_FRAME_STRIDE));
  const c0 = [0, 0, 0], c1 = [0, 0, 0];
  centreOfMass(def, bodies, c0, t0 * BODY_FRAME_STRIDE);
  centreOfMass(def, bodies, c1, t1 * BODY_FRAME_STRIDE);
  const peak = peakSpeeds(poses, t0, Math.min(t1 + 1, n - 1), fps);
  let fell = false;
  for (let k = t0; k < n && !fell; k++) fell = bodies[k * BODY_FRAME_STRIDE + 1]! < FELL_PELVIS_HEIGHT;
  return {
    spliceIn: seamQuality(poses, t0, fps, clipStart, 0),
    spliceOut: seamQuality(poses, t1, fps, clipEnd, 0),
    peakJointSpeed: peak.joint,
    peakRootSpeed: peak.root,
    characterPenetrationCm: NaN,
    groundPenetrationCm: groundPenetration(def, bodies, n) * 100,
    footSkateCm: footSkate(def, bodies, t0, t1, fps) * 100,
    maxPenetrationCm: Math.max(0, -low) * 100,
    comShift: [c1[0]! - c0[0]!, c1[1]! - c0[1]!, c1[2]! - c0[2]!],
    fell,
    activeTime: (t1 - t0) / fps,
  };
}
