/**
 * Quality figures of a response result (computed on every result): the two seams, foot skate,
 * ground penetration, the centre-of-mass shift and whether the recipient fell.
 */
import { BODY_COUNT, BODY_FRAME_STRIDE, BODY_STRIDE, JOINT_COUNT, POSE_JOINT_ROT, POSE_ROOT_ROT, POSE_STRIDE, SUPPORT_BODIES } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import { centreOfMass } from '../motion/fk.ts';
import { quatAngleBetween, type Num } from '../motion/quat.ts';
import { FELL_PELVIS_HEIGHT, type Quality, type SpliceQuality } from './types.ts';

const RAD2DEG = 180 / Math.PI;

/** A foot counts as planted while its sole is within this height of the ground, metres. */
export const PLANTED_HEIGHT = 0.025;

/** Worst rotation difference (degrees) over the root and every joint between two poses. */
export function poseErrorDeg(a: ArrayLike<number>, ao: number, b: ArrayLike<number>, bo: number): number {
  let worst = quatAngleBetween(a as Num, ao + POSE_ROOT_ROT, b as Num, bo + POSE_ROOT_ROT);
  for (let j = 0; j < JOINT_COUNT; j++) {
    const q = POSE_JOINT_ROT + 4 * j;
    worst = Math.max(worst, quatAngleBetween(a as Num, ao + q, b as Num, bo + q));
  }
  return worst * RAD2DEG;
}

/**
 * A seam at frame `i` of `poses` (fps): the pose error against `reference` (the pose the source
 * motion has there), and the jump between the root velocity into frame i and out of it (m/s).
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
  return { poseDeg, rootVelocityJump };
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
 * Largest horizontal slide (metres) of a planted foot over frames [from, to] of body transforms:
 * for each foot, the distance it travels while it stays planted, summed per planted interval.
 */
export function footSkate(def: CharacterDefinition, bodies: Float32Array, from: number, to: number): number {
  let worst = 0;
  for (const foot of SUPPORT_BODIES) {
    let run = 0;
    for (let k = from + 1; k <= to; k++) {
      const a = (k - 1) * BODY_FRAME_STRIDE, b = k * BODY_FRAME_STRIDE;
      const planted = bodyLowestY(def, bodies, a, foot) < PLANTED_HEIGHT && bodyLowestY(def, bodies, b, foot) < PLANTED_HEIGHT;
      if (!planted) {
        run = 0;
        continue;
      }
      const p = a + foot * BODY_STRIDE, q = b + foot * BODY_STRIDE;
      run += Math.hypot(bodies[q]! - bodies[p]!, bodies[q + 2]! - bodies[p + 2]!);
      worst = Math.max(worst, run);
    }
  }
  return worst;
}

/**
 * All quality figures of a recipient track. `bodies` are the track's body transforms (one frame per
 * pose), the transition spans frames [t0, t1], `clipStart` holds the pose the source motion has at
 * t0 (the recipient's clip at the impact) and `clipEnd` the found clip's frame at t1.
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
  let low = Infinity;
  for (let k = t0; k <= t1; k++) low = Math.min(low, frameLowestY(def, bodies, k * BODY_FRAME_STRIDE));
  const c0 = [0, 0, 0], c1 = [0, 0, 0];
  centreOfMass(def, bodies, c0, t0 * BODY_FRAME_STRIDE);
  centreOfMass(def, bodies, c1, t1 * BODY_FRAME_STRIDE);
  return {
    spliceIn: seamQuality(poses, t0, fps, clipStart, 0),
    spliceOut: seamQuality(poses, t1, fps, clipEnd, 0),
    footSkateCm: footSkate(def, bodies, t0, t1) * 100,
    maxPenetrationCm: Math.max(0, -low) * 100,
    comShift: [c1[0]! - c0[0]!, c1[1]! - c0[1]!, c1[2]! - c0[2]!],
    fell: bodies[t1 * BODY_FRAME_STRIDE + 1]! < FELL_PELVIS_HEIGHT,
  };
}
