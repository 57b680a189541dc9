/**
 * Where a foot touches the ground, for lockFeet (feet.ts): the sole's contact point (its lowest
 * shape point, made continuous where the foot lies nearly flat), held still over each step of a
 * planted run, or slid as a reference foot's slid.
 */
import { BODY_FRAME_STRIDE, BODY_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import { dcos, dsin } from '../motion/dmath.ts';
import { bodyLowestY } from './quality.ts';

const _p = new Float64Array(3);
/** Below this tilt (as the sine) of a foot axis from horizontal, its lowest point slides to the middle of the edge. */
const CONTACT_EDGE = 0.05;

function edgeSide(r: number): number {
  return Math.max(-1, Math.min(1, r / CONTACT_EDGE));
}

/**
 * Writes into _p the foot body's lowest shape point in its own frame at frame o of `bodies`, made
 * continuous: where an axis of the shape lies nearly flat, the point moves smoothly to the middle of
 * that edge or face rather than jumping between corners.
 */
function contactPoint(def: CharacterDefinition, bodies: Float64Array, o: number, foot: number): void {
  const t = o + foot * BODY_STRIDE;
  const qx = bodies[t + 3]!, qy = bodies[t + 4]!, qz = bodies[t + 5]!, qw = bodies[t + 6]!;
  // World y of each body axis: row 1 of the rotation.
  const r0 = 2 * (qx * qy + qw * qz), r1 = 1 - 2 * (qx * qx + qz * qz), r2 = 2 * (qy * qz - qw * qx);
  const s = def.bodies[foot]!.shape;
  _p[0] = s.center[0]; _p[1] = s.center[1]; _p[2] = s.center[2];
  if (s.kind === 'box') {
    _p[0] -= edgeSide(r0) * s.halfExtents[0];
    _p[1] -= edgeSide(r1) * s.halfExtents[1];
    _p[2] -= edgeSide(r2) * s.halfExtents[2];
  } else {
    const a = s.axis === 'x' ? 0 : s.axis === 'y' ? 1 : 2;
    _p[a] -= edgeSide(a === 0 ? r0 : a === 1 ? r1 : r2) * s.halfLength;
    _p[0] -= s.radius * r0; _p[1] -= s.radius * r1; _p[2] -= s.radius * r2;
  }
}

/**
 * One step of the contact-point integration: frame `to` (next to `from`, whose horizontal
 * correction corr[4 from], corr[4 from + 2] is set, and every heading correction corr[4 f + 3] of
 * both) gets the horizontal correction that keeps the contact point of the step's earlier frame
 * where it is in the corrected `from`.
 */
export function contactStep(def: CharacterDefinition, bodies: Float64Array, foot: number, from: number, to: number, corr: Float64Array): void {
  contactPoint(def, bodies, Math.min(from, to) * BODY_FRAME_STRIDE, foot);
  const fo = foot * BODY_STRIDE;
  let x = 0, z = 0;
  for (let side = 0; side < 2; side++) {
    const f = side === 0 ? from : to;
    const t = f * BODY_FRAME_STRIDE + fo;
    const qx = bodies[t + 3]!, qy = bodies[t + 4]!, qz = bodies[t + 5]!, qw = bodies[t + 6]!;
    const vx = _p[0]!, vy = _p[1]!, vz = _p[2]!;
    const tx = 2 * (qy * vz - qz * vy), ty = 2 * (qz * vx - qx * vz), tz = 2 * (qx * vy - qy * vx);
    const wx = vx + qw * tx + (qy * tz - qz * ty), wz = vz + qw * tz + (qx * ty - qy * tx);
    // Turned by the frame's heading correction about world Y, from the ankle.
    const c = dcos(corr[4 * f + 3]!), sn = dsin(corr[4 * f + 3]!);
    const px = bodies[t]! + corr[4 * f]! + wx * c + wz * sn, pz = bodies[t + 2]! + corr[4 * f + 2]! - wx * sn + wz * c;
    // side 0: the point in the corrected `from`; side 1: where the uncorrected ankle of `to` puts it.
    if (side === 0) { x = px; z = pz; } else { x -= px - corr[4 * f]!; z -= pz - corr[4 * f + 2]!; }
  }
  corr[4 * to] = x;
  corr[4 * to + 2] = z;
}

/**
 * Adds to the horizontal corrections of frames s + 1 .. e the summed slide of the reference foot's
 * contact point (its lowest point at each step's first frame, as contactStep holds it) over the
 * steps where that foot is down at both ends (sole below `down`).
 */
export function slideAlong(def: CharacterDefinition, ref: Float64Array, foot: number, s: number, e: number, down: number, corr: Float64Array): void {
  const fo = foot * BODY_STRIDE;
  let sx = 0, sz = 0;
  for (let f = s; f < e; f++) {
    const ao = f * BODY_FRAME_STRIDE, bo = ao + BODY_FRAME_STRIDE;
    if (bodyLowestY(def, ref, ao, foot) < down && bodyLowestY(def, ref, bo, foot) < down) {
      contactPoint(def, ref, ao, foot);
      const vx = _p[0]!, vy = _p[1]!, vz = _p[2]!;
      for (let side = 0; side < 2; side++) {
        const t = (side === 0 ? ao : bo) + fo;
        const qx = ref[t + 3]!, qy = ref[t + 4]!, qz = ref[t + 5]!, qw = ref[t + 6]!;
        const tx = 2 * (qy * vz - qz * vy), ty = 2 * (qz * vx - qx * vz), tz = 2 * (qx * vy - qy * vx);
        const wx = ref[t]! + vx + qw * tx + (qy * tz - qz * ty), wz = ref[t + 2]! + vz + qw * tz + (qx * ty - qy * tx);
        const sign = side === 0 ? -1 : 1;
        sx += sign * wx;
        sz += sign * wz;
      }
    }
    corr[4 * (f + 1)]! += sx;
    corr[4 * (f + 1) + 2]! += sz;
  }
}
