/**
 * Test scenes and independent measurements for tests/wasm: poses, body velocities and momenta
 * computed in TypeScript from a pose and a velocity (not by the module), lowest shape points.
 */
import { BODY_COUNT, BODY_FRAME_STRIDE, JOINT_COUNT, POSE_STRIDE, VEL_STRIDE } from '../../src/core/character/layout.ts';
import type { CharacterDefinition } from '../../src/core/character/types.ts';
import { computeBodyTransforms } from '../../src/core/motion/fk.ts';
import { quatFromAxisAngle, quatRotate } from '../../src/core/motion/quat.ts';

/** The rest pose with the root pivot at (x, y, z). */
export function restPose(y: number, x = 0, z = 0): Float64Array {
  const p = new Float64Array(POSE_STRIDE);
  p[0] = x;
  p[1] = y;
  p[2] = z;
  for (let j = 0; j <= JOINT_COUNT; j++) p[6 + 4 * j] = 1;
  return p;
}

/** A posture with every joint turned by a different rotation (up to ~0.6 rad). */
export function bentPose(y: number): Float64Array {
  const p = restPose(y);
  for (let j = 0; j < JOINT_COUNT; j++) {
    const ax = Math.sin(1.3 * j + 0.2), ay = Math.cos(0.7 * j + 1.1), az = Math.sin(0.5 * j + 2.0);
    const n = Math.hypot(ax, ay, az);
    quatFromAxisAngle(ax / n, ay / n, az / n, 0.25 + 0.35 * ((j * 7) % 5) / 4, p, 7 + 4 * j);
  }
  return p;
}

/** A velocity with every coordinate nonzero (a tumbling, flailing character). */
export function tumblingVelocity(): Float64Array {
  const v = new Float64Array(VEL_STRIDE);
  v[0] = 0.3; v[1] = 1.2; v[2] = -0.4;
  v[3] = 2.0; v[4] = -1.1; v[5] = 1.5;
  for (let i = 6; i < VEL_STRIDE; i++) v[i] = 1.5 * Math.sin(0.9 * i + 0.3);
  return v;
}

const _r = new Float64Array(3);

function rotate(bodies: Float64Array, b: number, v: ArrayLike<number>, out: Float64Array): void {
  quatRotate(bodies, b * 7 + 3, v as number[], 0, out, 0);
}

/**
 * World COM velocity and angular velocity of every body (3 each, body-major), from a pose and a
 * velocity in layout.ts's conventions, by recursion down the tree. Also returns the transforms.
 */
export function bodyMotion(def: CharacterDefinition, pose: ArrayLike<number>, vel: ArrayLike<number>) {
  const bodies = new Float64Array(BODY_FRAME_STRIDE);
  computeBodyTransforms(def, pose, 1, bodies);
  const com = new Float64Array(3 * BODY_COUNT);
  const v = new Float64Array(3 * BODY_COUNT); // pivot (origin) velocity first, COM velocity after
  const w = new Float64Array(3 * BODY_COUNT);
  const vo = new Float64Array(3 * BODY_COUNT);
  for (let b = 0; b < BODY_COUNT; b++) {
    const d = def.bodies[b]!;
    rotate(bodies, b, d.com, _r);
    for (let k = 0; k < 3; k++) com[3 * b + k] = bodies[7 * b + k]! + _r[k]!;
    if (b === 0) {
      for (let k = 0; k < 3; k++) {
        vo[k] = vel[k]!;
        w[k] = vel[3 + k]!;
      }
    } else {
      const p = d.parent;
      rotate(bodies, b, [vel[6 + 3 * (b - 1)]!, vel[7 + 3 * (b - 1)]!, vel[8 + 3 * (b - 1)]!], _r);
      for (let k = 0; k < 3; k++) w[3 * b + k] = w[3 * p + k]! + _r[k]!;
      const dx = bodies[7 * b]! - bodies[7 * p]!, dy = bodies[7 * b + 1]! - bodies[7 * p + 1]!, dz = bodies[7 * b + 2]! - bodies[7 * p + 2]!;
      const wx = w[3 * p]!, wy = w[3 * p + 1]!, wz = w[3 * p + 2]!;
      vo[3 * b] = vo[3 * p]! + wy * dz - wz * dy;
      vo[3 * b + 1] = vo[3 * p + 1]! + wz * dx - wx * dz;
      vo[3 * b + 2] = vo[3 * p + 2]! + wx * dy - wy * dx;
    }
    const rx = com[3 * b]! - bodies[7 * b]!, ry = com[3 * b + 1]! - bodies[7 * b + 1]!, rz = com[3 * b + 2]! - bodies[7 * b + 2]!;
    const wx = w[3 * b]!, wy = w[3 * b + 1]!, wz = w[3 * b + 2]!;
    v[3 * b] = vo[3 * b]! + wy * rz - wz * ry;
    v[3 * b + 1] = vo[3 * b + 1]! + wz * rx - wx * rz;
    v[3 * b + 2] = vo[3 * b + 2]! + wx * ry - wy * rx;
  }
  return { bodies, com, v, w };
}

/** Linear momentum (kg m/s) and angular momentum about the world origin (kg m^2/s). */
export function momentum(def: CharacterDefinition, pose: ArrayLike<number>, vel: ArrayLike<number>) {
  const { bodies, com, v, w } = bodyMotion(def, pose, vel);
  const lin = [0, 0, 0], ang = [0, 0, 0];
  const local = new Float64Array(3), t = new Float64Array(3);
  const conj = new Float64Array(4);
  for (let b = 0; b < BODY_COUNT; b++) {
    const d = def.bodies[b]!;
    const m = d.mass;
    const cx = com[3 * b]!, cy = com[3 * b + 1]!, cz = com[3 * b + 2]!;
    const vx = v[3 * b]!, vy = v[3 * b + 1]!, vz = v[3 * b + 2]!;
    lin[0] += m * vx; lin[1] += m * vy; lin[2] += m * vz;
    ang[0] += m * (cy * vz - cz * vy);
    ang[1] += m * (cz * vx - cx * vz);
    ang[2] += m * (cx * vy - cy * vx);
    // Spin: R I R^T w, with w taken into the body frame and back.
    conj[0] = -bodies[7 * b + 3]!; conj[1] = -bodies[7 * b + 4]!; conj[2] = -bodies[7 * b + 5]!; conj[3] = bodies[7 * b + 6]!;
    quatRotate(conj, 0, w, 3 * b, local, 0);
    local[0] *= d.inertia[0]; local[1] *= d.inertia[1]; local[2] *= d.inertia[2];
    quatRotate(bodies, 7 * b + 3, local, 0, t, 0);
    ang[0] += t[0]!; ang[1] += t[1]!; ang[2] += t[2]!;
  }
  return { lin, ang };
}

/** The lowest y of any point of body b's shape, given body transforms (7 per body). */
export function lowestY(def: CharacterDefinition, bodies: ArrayLike<number>, b: number): number {
  const s = def.bodies[b]!.shape;
  const q = bodies as number[];
  const pts: number[][] = [];
  let radius = 0;
  if (s.kind === 'capsule') {
    const a = [0, 0, 0];
    a['xyz'.indexOf(s.axis)] = s.halfLength;
    pts.push([s.center[0] + a[0]!, s.center[1] + a[1]!, s.center[2] + a[2]!]);
    pts.push([s.center[0] - a[0]!, s.center[1] - a[1]!, s.center[2] - a[2]!]);
    radius = s.radius;
  } else {
    for (let i = 0; i < 8; i++) {
      pts.push([
        s.center[0] + (i & 1 ? 1 : -1) * s.halfExtents[0],
        s.center[1] + (i & 2 ? 1 : -1) * s.halfExtents[1],
        s.center[2] + (i & 4 ? 1 : -1) * s.halfExtents[2],
      ]);
    }
  }
  let low = Infinity;
  const out = new Float64Array(3);
  for (const p of pts) {
    quatRotate(q, 7 * b + 3, p, 0, out, 0);
    low = Math.min(low, q[7 * b + 1]! + out[1]! - radius);
  }
  return low;
}

/** Root height at which the rest pose's soles touch y = 0 (from the foot box of body 12). */
export function standingHeight(def: CharacterDefinition): number {
  const bodies = new Float64Array(BODY_FRAME_STRIDE);
  computeBodyTransforms(def, restPose(0), 1, bodies);
  let low = Infinity;
  for (let b = 0; b < BODY_COUNT; b++) low = Math.min(low, lowestY(def, bodies, b));
  return -low;
}
