/**
 * Forward kinematics: poses (POSE_STRIDE layout) to world body transforms (BODY_STRIDE layout), and
 * the centre of mass of a frame of body transforms. Metres, Y up, quaternions (x, y, z, w).
 *
 * Body b's world rotation is parent rotation * joint rotation (joint b - 1); its origin (the joint
 * pivot) is the parent's origin plus the parent's rotation applied to jointOffset. The pelvis takes
 * the root position and rotation directly. Allocation-free after the first call for a definition.
 */
import {
  BODY_COUNT,
  BODY_FRAME_STRIDE,
  BODY_STRIDE,
  POSE_JOINT_ROT,
  POSE_ROOT_POS,
  POSE_ROOT_ROT,
  POSE_STRIDE,
} from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';

interface Compiled {
  parent: Int32Array;
  offset: Float64Array; // 3 per body
  com: Float64Array; // 3 per body
  mass: Float64Array;
  totalMass: number;
}

const compiled = new WeakMap<CharacterDefinition, Compiled>();

function compile(def: CharacterDefinition): Compiled {
  let c = compiled.get(def);
  if (c) return c;
  if (def.bodies.length !== BODY_COUNT) {
    throw new Error(`Burst.FK: character "${def.name}": expected ${BODY_COUNT} bodies, got ${def.bodies.length}`);
  }
  const parent = new Int32Array(BODY_COUNT);
  const offset = new Float64Array(3 * BODY_COUNT);
  const com = new Float64Array(3 * BODY_COUNT);
  const mass = new Float64Array(BODY_COUNT);
  let totalMass = 0;
  for (let b = 0; b < BODY_COUNT; b++) {
    const body = def.bodies[b]!;
    parent[b] = body.parent;
    if (b > 0 && !(body.parent >= 0 && body.parent < b)) {
      throw new Error(`Burst.FK: character "${def.name}": body ${b} (${body.name}) has parent ${body.parent}, expected 0..${b - 1}`);
    }
    offset.set(body.jointOffset, 3 * b);
    com.set(body.com, 3 * b);
    mass[b] = body.mass;
    totalMass += body.mass;
  }
  c = { parent, offset, com, mass, totalMass };
  compiled.set(def, c);
  return c;
}

const _frame = new Float64Array(BODY_FRAME_STRIDE);

/**
 * Computes the world transform of every body for frames [0, frameCount) of `poses` (frame-major,
 * POSE_STRIDE floats each, starting at poseOffset) into `out` (frame-major, BODY_FRAME_STRIDE floats
 * each, starting at outOffset). The caller owns both arrays. Rotations are normalised on output.
 */
export function computeBodyTransforms(
  def: CharacterDefinition,
  poses: ArrayLike<number>,
  frameCount: number,
  out: Float32Array | Float64Array,
  poseOffset = 0,
  outOffset = 0,
): void {
  const c = compile(def);
  if (poseOffset + frameCount * POSE_STRIDE > poses.length) {
    throw new Error(`Burst.FK: poses hold ${poses.length} floats, need ${poseOffset + frameCount * POSE_STRIDE} for ${frameCount} frames`);
  }
  if (outOffset + frameCount * BODY_FRAME_STRIDE > out.length) {
    throw new Error(`Burst.FK: out holds ${out.length} floats, need ${outOffset + frameCount * BODY_FRAME_STRIDE} for ${frameCount} frames`);
  }
  const f = _frame;
  const parent = c.parent;
  const off = c.offset;
  for (let i = 0; i < frameCount; i++) {
    const p = poseOffset + i * POSE_STRIDE;
    f[0] = poses[p + POSE_ROOT_POS]!;
    f[1] = poses[p + POSE_ROOT_POS + 1]!;
    f[2] = poses[p + POSE_ROOT_POS + 2]!;
    let qx = poses[p + POSE_ROOT_ROT]!, qy = poses[p + POSE_ROOT_ROT + 1]!;
    let qz = poses[p + POSE_ROOT_ROT + 2]!, qw = poses[p + POSE_ROOT_ROT + 3]!;
    let n = 1 / Math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
    f[3] = qx * n; f[4] = qy * n; f[5] = qz * n; f[6] = qw * n;
    for (let b = 1; b < BODY_COUNT; b++) {
      const pb = parent[b]! * BODY_STRIDE;
      const px = f[pb + 3]!, py = f[pb + 4]!, pz = f[pb + 5]!, pw = f[pb + 6]!;
      // origin = parent origin + parent rotation applied to the joint offset
      const vx = off[3 * b]!, vy = off[3 * b + 1]!, vz = off[3 * b + 2]!;
      const tx = 2 * (py * vz - pz * vy);
      const ty = 2 * (pz * vx - px * vz);
      const tz = 2 * (px * vy - py * vx);
      const o = b * BODY_STRIDE;
      f[o] = f[pb]! + vx + pw * tx + (py * tz - pz * ty);
      f[o + 1] = f[pb + 1]! + vy + pw * ty + (pz * tx - px * tz);
      f[o + 2] = f[pb + 2]! + vz + pw * tz + (px * ty - py * tx);
      // rotation = parent rotation * joint rotation
      const j = p + POSE_JOINT_ROT + 4 * (b - 1);
      const jx = poses[j]!, jy = poses[j + 1]!, jz = poses[j + 2]!, jw = poses[j + 3]!;
      qx = pw * jx + px * jw + py * jz - pz * jy;
      qy = pw * jy - px * jz + py * jw + pz * jx;
      qz = pw * jz + px * jy - py * jx + pz * jw;
      qw = pw * jw - px * jx - py * jy - pz * jz;
      n = 1 / Math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
      f[o + 3] = qx * n; f[o + 4] = qy * n; f[o + 5] = qz * n; f[o + 6] = qw * n;
    }
    const base = outOffset + i * BODY_FRAME_STRIDE;
    for (let k = 0; k < BODY_FRAME_STRIDE; k++) out[base + k] = f[k]!;
  }
}

/**
 * Writes the world centre of mass (metres) of one frame of body transforms (BODY_FRAME_STRIDE floats
 * at `offset` in `bodies`) into out[outOffset..+2], weighting each body's COM (def.bodies[b].com,
 * in the body frame) by its mass.
 */
export function centreOfMass(
  def: CharacterDefinition,
  bodies: ArrayLike<number>,
  out: Float32Array | Float64Array | number[],
  offset = 0,
  outOffset = 0,
): void {
  const c = compile(def);
  let sx = 0, sy = 0, sz = 0;
  for (let b = 0; b < BODY_COUNT; b++) {
    const o = offset + b * BODY_STRIDE;
    const qx = bodies[o + 3]!, qy = bodies[o + 4]!, qz = bodies[o + 5]!, qw = bodies[o + 6]!;
    const vx = c.com[3 * b]!, vy = c.com[3 * b + 1]!, vz = c.com[3 * b + 2]!;
    const tx = 2 * (qy * vz - qz * vy);
    const ty = 2 * (qz * vx - qx * vz);
    const tz = 2 * (qx * vy - qy * vx);
    const m = c.mass[b]!;
    sx += m * (bodies[o]! + vx + qw * tx + (qy * tz - qz * ty));
    sy += m * (bodies[o + 1]! + vy + qw * ty + (qz * tx - qx * tz));
    sz += m * (bodies[o + 2]! + vz + qw * tz + (qx * ty - qy * tx));
  }
  const inv = 1 / c.totalMass;
  out[outOffset] = sx * inv;
  out[outOffset + 1] = sy * inv;
  out[outOffset + 2] = sz * inv;
}

/** Allocates and fills the body transforms of every frame of `poses` (frameCount * BODY_FRAME_STRIDE floats). */
export function bodyTransformsOf(def: CharacterDefinition, poses: Float32Array, frameCount: number): Float32Array {
  const out = new Float32Array(frameCount * BODY_FRAME_STRIDE);
  computeBodyTransforms(def, poses, frameCount, out);
  return out;
}
