/**
 * Placing a clip in the world: a rotation about +Y (yaw, radians) followed by a horizontal
 * translation (x, z), applied to the root. Joint rotations are relative and do not change.
 * Heading: the yaw of the pelvis's forward axis (+Z of its frame) projected on the ground, so that
 * the placed rotation of +Z is (sin yaw, 0, cos yaw).
 */
import { BODY_FRAME_STRIDE, POSE_ROOT_POS, POSE_ROOT_ROT, POSE_STRIDE, VEL_ROOT_ANG, VEL_ROOT_LIN } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import { centreOfMass, computeBodyTransforms } from '../motion/fk.ts';
import { datan2, dcos, dsin } from '../motion/dmath.ts';

export interface Placement {
  yaw: number;
  x: number;
  z: number;
}

export const IDENTITY_PLACEMENT: Placement = { yaw: 0, x: 0, z: 0 };

/** Heading (radians) of a rotation quaternion (x, y, z, w) at q[o]: the yaw of its +Z axis on the ground. */
export function headingOf(q: ArrayLike<number>, o: number): number {
  const x = q[o]!, y = q[o + 1]!, z = q[o + 2]!, w = q[o + 3]!;
  // R * (0, 0, 1), x and z components
  const fx = 2 * (x * z + w * y);
  const fz = 1 - 2 * (x * x + y * y);
  return datan2(fx, fz);
}

/** Applies a placement to the root of a pose in place (POSE layout at offset o). */
export function placePose(pl: Placement, pose: Float32Array | Float64Array, o = 0): void {
  const c = dcos(pl.yaw), s = dsin(pl.yaw);
  const px = pose[o + POSE_ROOT_POS]!, pz = pose[o + POSE_ROOT_POS + 2]!;
  pose[o + POSE_ROOT_POS] = c * px + s * pz + pl.x;
  pose[o + POSE_ROOT_POS + 2] = -s * px + c * pz + pl.z;
  // q' = qy(yaw) * q
  const hs = dsin(pl.yaw / 2), hc = dcos(pl.yaw / 2);
  const r = o + POSE_ROOT_ROT;
  const qx = pose[r]!, qy = pose[r + 1]!, qz = pose[r + 2]!, qw = pose[r + 3]!;
  pose[r] = hc * qx + hs * qz;
  pose[r + 1] = hc * qy + hs * qw;
  pose[r + 2] = hc * qz - hs * qx;
  pose[r + 3] = hc * qw - hs * qy;
}

/** Rotates a pose velocity's root terms (VEL layout at offset o) by the placement's yaw, in place. */
export function placeVelocity(pl: Placement, vel: Float32Array | Float64Array, o = 0): void {
  const c = dcos(pl.yaw), s = dsin(pl.yaw);
  for (const k of [VEL_ROOT_LIN, VEL_ROOT_ANG]) {
    const vx = vel[o + k]!, vz = vel[o + k + 2]!;
    vel[o + k] = c * vx + s * vz;
    vel[o + k + 2] = -s * vx + c * vz;
  }
}

/** Maps a point (x, z) through a placement. */
export function placePoint(pl: Placement, x: number, z: number): [number, number] {
  const c = dcos(pl.yaw), s = dsin(pl.yaw);
  return [c * x + s * z + pl.x, -s * x + c * z + pl.z];
}

/**
 * The placement that puts a root at (rx, rz) with heading h (its unplaced values) at world
 * (tx, tz) with heading th.
 */
export function placementFor(rx: number, rz: number, h: number, tx: number, tz: number, th: number): Placement {
  const yaw = wrapAngle(th - h);
  const c = dcos(yaw), s = dsin(yaw);
  return { yaw, x: tx - (c * rx + s * rz), z: tz - (-s * rx + c * rz) };
}

/** Wraps an angle to (-pi, pi]. */
export function wrapAngle(a: number): number {
  let r = a % (2 * Math.PI);
  if (r <= -Math.PI) r += 2 * Math.PI;
  else if (r > Math.PI) r -= 2 * Math.PI;
  return r;
}

/**
 * Where the found clip goes: its heading on the pelvis's at simulation 2's last frame (K), and its
 * horizontal centre of mass at the match frame on simulation 2's at K. The blend spreads the root's
 * error at K over the transition, so the body carries the momentum the physics gave it into the
 * clip: placed by a support foot instead, a clip standing upright over its foot pulls a pushed,
 * leaning body back by the lean (or throws it forward), and the spread turns that into a root
 * velocity the hit never gave (measured on the quality grid: 24 of 48 strength pairs failed
 * "stronger pushes farther" placed by the foot, 19 by the centre of mass; foot skate fails 27 and
 * 22, attacker overlaps 6 and 3). A foot that must then move to the clip's stance steps
 * (swing.ts stepFeet).
 */
export function clipPlacement(def: CharacterDefinition, clipAt: Float32Array, sim2: Float32Array, sim2Bodies: Float32Array, K: number): Placement {
  const clipBodies = new Float32Array(BODY_FRAME_STRIDE);
  computeBodyTransforms(def, clipAt, 1, clipBodies);
  const yaw = wrapAngle(headingOf(sim2, K * POSE_STRIDE + POSE_ROOT_ROT) - headingOf(clipAt, POSE_ROOT_ROT));
  const cClip = [0, 0, 0], cSim = [0, 0, 0];
  centreOfMass(def, clipBodies, cClip);
  centreOfMass(def, sim2Bodies, cSim, K * BODY_FRAME_STRIDE);
  const c = dcos(yaw), sn = dsin(yaw);
  return { yaw, x: cSim[0]! - (c * cClip[0]! + sn * cClip[2]!), z: cSim[2]! - (-sn * cClip[0]! + c * cClip[2]!) };
}
