/**
 * Two-bone IK for a leg of the Burst character: the hip and knee turned so that the ankle reaches a
 * target, the knee kept in its bending plane, the foot's world orientation kept or set. Used by the
 * final blend's foot locking (feet.ts) and swing lift (swing.ts).
 *
 * Frames: world, metres, Y up, right-handed; quaternions (x, y, z, w); poses in the POSE layout of
 * ../character/layout.ts. A leg is the hip joint (pelvis to thigh), the knee (thigh to shin) and
 * the ankle (shin to foot); the IK target is the ankle joint, the foot body's frame origin.
 * Nothing here allocates: scratch lives at module level, as three.js does it.
 */
import { POSE_JOINT_ROT, POSE_ROOT_POS, POSE_ROOT_ROT } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import { quatFromBasis, quatMul, quatMulConjA, quatMulConjB, quatNormalize, type Num } from '../motion/quat.ts';
import { dexp, dsin } from '../motion/dmath.ts';

export type Leg = 'right' | 'left';

/** The joints and bodies of each leg (joint j attaches body j + 1 to its parent). */
export const LEG_PARTS: Readonly<Record<Leg, { hip: number; knee: number; ankle: number; thigh: number; shin: number; foot: number }>> = {
  right: { hip: 9, knee: 10, ankle: 11, thigh: 10, shin: 11, foot: 12 },
  left: { hip: 12, knee: 13, ankle: 14, thigh: 13, shin: 14, foot: 15 },
};

/**
 * Width (metres) of the IK's soft reach zone: a target farther than the leg's full length minus
 * this is approached exponentially, never reached, so the knee straightens smoothly and never snaps
 * (at 1 cm the knee bends 18 degrees where the zone starts and, as the target runs away at 1 m/s,
 * turns at most 16 rad/s).
 */
export const IK_SOFTNESS = 0.01;

/**
 * A knee bent less than this (the sine of its bend about the thigh's own lateral axis, 2 degrees)
 * is taken to bend forward about that axis: a straight or overstretched leg has no bending plane
 * of its own, and the knee must not fold backwards.
 */
const MIN_FORWARD_BEND = dsin((2 * Math.PI) / 180);

// Scratch: quaternions at multiples of 4, basis vectors after them.
const _q = new Float64Array(44);
const R0 = 0, Q1 = 4, Q2 = 8, Q3 = 12, QF = 16, QB = 20, QN = 24, QR = 28, QH = 32, QK = 36, QA = 40;
const _b = new Float64Array(9);

function writeJoint(pose: Num, o: number, q: Num, qo: number): void {
  quatNormalize(q, qo);
  // Keep the joint's track in the hemisphere it was in (q and -q are the same rotation).
  const s = pose[o]! * q[qo]! + pose[o + 1]! * q[qo + 1]! + pose[o + 2]! * q[qo + 2]! + pose[o + 3]! * q[qo + 3]! < 0 ? -1 : 1;
  for (let c = 0; c < 4; c++) pose[o + c] = s * q[qo + c]!;
}

/**
 * Writes into _q[oo..] the rotation taking the world axes to the orthonormal frame (e, n, e x n):
 * e is a unit vector, n is orthogonalised against it here (any perpendicular when n lies along e).
 */
function basisRotation(ex: number, ey: number, ez: number, nx: number, ny: number, nz: number, oo: number): void {
  const b = _b;
  const d = nx * ex + ny * ey + nz * ez;
  nx -= d * ex; ny -= d * ey; nz -= d * ez;
  let l = Math.hypot(nx, ny, nz);
  if (l < 1e-12) {
    // n along e: any axis perpendicular to e stands in, as long as the new frame uses its image.
    if (Math.abs(ex) < 0.9) { nx = 0; ny = ez; nz = -ey; } else { nx = -ez; ny = 0; nz = ex; }
    l = Math.hypot(nx, ny, nz);
  }
  nx /= l; ny /= l; nz /= l;
  b[0] = ex; b[1] = ey; b[2] = ez;
  b[3] = nx; b[4] = ny; b[5] = nz;
  b[6] = ey * nz - ez * ny; b[7] = ez * nx - ex * nz; b[8] = ex * ny - ey * nx;
  quatFromBasis(b, 0, b, 3, b, 6, _q, oo);
}

/**
 * Writes into _q[QR..] the rotation taking the frame (e, n, e x n) to (f, m, f x m): e and f are
 * unit vectors, n and m are orthogonalised against them (basisRotation).
 */
function frameRotation(
  ex: number, ey: number, ez: number, nx: number, ny: number, nz: number,
  fx: number, fy: number, fz: number, mx: number, my: number, mz: number,
): void {
  basisRotation(ex, ey, ez, nx, ny, nz, QB);
  basisRotation(fx, fy, fz, mx, my, mz, QN);
  quatMulConjB(_q, QN, _q, QB, _q, QR);
}

/**
 * Two-bone IK for one leg of one pose, in place: turns the hip and the knee so that the ankle joint
 * (the foot body's origin) reaches `target` (world, metres, 3 floats at targetOffset), and sets
 * the ankle so that the foot body's world rotation is `rotation` (x y z w at rotationOffset) or,
 * when `rotation` is null, stays what it was. Only the leg's three joint rotations change; the
 * root and every other joint are left as they are, so the pelvis and the other leg do not move.
 *
 * The knee bends in the plane it bends in now: the knee's current direction from the hip-ankle
 * line is the pole, projected off the new hip-target line. A knee bent less than 2 degrees (a
 * straight leg has no plane) bends forward about the thigh's own lateral axis. A target beyond the
 * leg's reach is approached softly (IK_SOFTNESS): the leg then points at it, nearly straight. The
 * soft zone starts at the full length minus `softness`, or at the current hip-ankle distance if
 * that is longer, so that a target at the current ankle leaves the leg where it is.
 *
 * Returns the distance (metres) by which the ankle falls short of the target (0 when reachable),
 * or NaN, leaving the pose untouched, if the pose or the target is not finite. Written joint
 * rotations are unit quaternions, each in the hemisphere of the rotation it replaces.
 */
export function twoBoneIk(
  def: CharacterDefinition,
  pose: Num,
  offset: number,
  leg: Leg,
  target: ArrayLike<number>,
  targetOffset = 0,
  rotation: ArrayLike<number> | null = null,
  rotationOffset = 0,
  softness = IK_SOFTNESS,
): number {
  const parts = LEG_PARTS[leg];
  const q = _q;
  const jh = offset + POSE_JOINT_ROT + 4 * parts.hip;
  const jk = offset + POSE_JOINT_ROT + 4 * parts.knee;
  const ja = offset + POSE_JOINT_ROT + 4 * parts.ankle;
  for (let c = 0; c < 4; c++) q[R0 + c] = pose[offset + POSE_ROOT_ROT + c]!;
  quatNormalize(q, R0);
  quatMul(q, R0, pose, jh, q, Q1);
  quatNormalize(q, Q1);
  quatMul(q, Q1, pose, jk, q, Q2);
  quatNormalize(q, Q2);
  quatMul(q, Q2, pose, ja, q, Q3);
  quatNormalize(q, Q3);

  // Hip pivot H (world), thigh bone u = K - H, shin bone v = A - K.
  const oh = def.bodies[parts.thigh]!.jointOffset, os = def.bodies[parts.shin]!.jointOffset, of = def.bodies[parts.foot]!.jointOffset;
  let r0 = 0, r1 = 0, r2 = 0;
  {
    const x = q[R0]!, y = q[R0 + 1]!, z = q[R0 + 2]!, w = q[R0 + 3]!;
    const tx = 2 * (y * oh[2] - z * oh[1]), ty = 2 * (z * oh[0] - x * oh[2]), tz = 2 * (x * oh[1] - y * oh[0]);
    r0 = oh[0] + w * tx + (y * tz - z * ty); r1 = oh[1] + w * ty + (z * tx - x * tz); r2 = oh[2] + w * tz + (x * ty - y * tx);
  }
  const hx = pose[offset + POSE_ROOT_POS]! + r0, hy = pose[offset + POSE_ROOT_POS + 1]! + r1, hz = pose[offset + POSE_ROOT_POS + 2]! + r2;
  let ux: number, uy: number, uz: number, vx: number, vy: number, vz: number;
  {
    const x = q[Q1]!, y = q[Q1 + 1]!, z = q[Q1 + 2]!, w = q[Q1 + 3]!;
    const tx = 2 * (y * os[2] - z * os[1]), ty = 2 * (z * os[0] - x * os[2]), tz = 2 * (x * os[1] - y * os[0]);
    ux = os[0] + w * tx + (y * tz - z * ty); uy = os[1] + w * ty + (z * tx - x * tz); uz = os[2] + w * tz + (x * ty - y * tx);
  }
  {
    const x = q[Q2]!, y = q[Q2 + 1]!, z = q[Q2 + 2]!, w = q[Q2 + 3]!;
    const tx = 2 * (y * of[2] - z * of[1]), ty = 2 * (z * of[0] - x * of[2]), tz = 2 * (x * of[1] - y * of[0]);
    vx = of[0] + w * tx + (y * tz - z * ty); vy = of[1] + w * ty + (z * tx - x * tz); vz = of[2] + w * tz + (x * ty - y * tx);
  }
  const l1 = Math.hypot(ux, uy, uz), l2 = Math.hypot(vx, vy, vz);
  const bx = ux + vx, by = uy + vy, bz = uz + vz;
  const d0 = Math.hypot(bx, by, bz);
  const tx0 = target[targetOffset]! - hx, ty0 = target[targetOffset + 1]! - hy, tz0 = target[targetOffset + 2]! - hz;
  const dist = Math.hypot(tx0, ty0, tz0);
  if (!Number.isFinite(dist + d0 + hx + hy + hz) || !(l1 > 0 && l2 > 0)) return NaN;
  if (rotation && !Number.isFinite(rotation[rotationOffset]! + rotation[rotationOffset + 1]! + rotation[rotationOffset + 2]! + rotation[rotationOffset + 3]!)) return NaN;

  // The knee's hinge n: u x v over l1 l2 is sin(bend) along it; kept bending forward (see
  // MIN_FORWARD_BEND) about the thigh's lateral axis x.
  let nx = (uy * vz - uz * vy) / (l1 * l2), ny = (uz * vx - ux * vz) / (l1 * l2), nz = (ux * vy - uy * vx) / (l1 * l2);
  {
    const x = q[Q1]!, y = q[Q1 + 1]!, z = q[Q1 + 2]!, w = q[Q1 + 3]!;
    const ax = 1 - 2 * (y * y + z * z), ay = 2 * (x * y + w * z), az = 2 * (x * z - w * y);
    const g = nx * ax + ny * ay + nz * az;
    if (g < MIN_FORWARD_BEND) {
      nx += (MIN_FORWARD_BEND - g) * ax; ny += (MIN_FORWARD_BEND - g) * ay; nz += (MIN_FORWARD_BEND - g) * az;
    }
  }
  // The old and new hip-ankle directions, and the knee's direction m off the line (b x n).
  const bhx = d0 > 1e-9 ? bx / d0 : 0, bhy = d0 > 1e-9 ? by / d0 : -1, bhz = d0 > 1e-9 ? bz / d0 : 0;
  const thx = dist > 1e-9 ? tx0 / dist : bhx, thy = dist > 1e-9 ? ty0 / dist : bhy, thz = dist > 1e-9 ? tz0 / dist : bhz;
  let mx = bhy * nz - bhz * ny, my = bhz * nx - bhx * nz, mz = bhx * ny - bhy * nx;
  let dm = mx * thx + my * thy + mz * thz;
  let px = mx - dm * thx, py = my - dm * thy, pz = mz - dm * thz;
  let lp = Math.hypot(px, py, pz);
  if (lp < 1e-6) {
    // The target lies along the knee's direction: project the hinge instead (m = t x n).
    dm = nx * thx + ny * thy + nz * thz;
    const qx = nx - dm * thx, qy = ny - dm * thy, qz = nz - dm * thz;
    px = thy * qz - thz * qy; py = thz * qx - thx * qz; pz = thx * qy - thy * qx;
    lp = Math.hypot(px, py, pz);
  }
  px /= lp; py /= lp; pz /= lp;
  // New hinge n' = m' x t.
  const n2x = py * thz - pz * thy, n2y = pz * thx - px * thz, n2z = px * thy - py * thx;

  // Reach, softly clamped, and the hip's angle by the law of cosines.
  const lmax = l1 + l2;
  const start = Math.max(lmax - softness, Math.min(d0, lmax));
  const zone = lmax - start;
  let d = dist;
  if (d > start) d = zone > 1e-9 ? start + zone * (1 - dexp(-(d - start) / zone)) : start;
  d = Math.max(d, Math.abs(l1 - l2) + 1e-4 * lmax);
  const ca = Math.min(1, Math.max(-1, (l1 * l1 + d * d - l2 * l2) / (2 * l1 * d)));
  const sa = Math.sqrt(Math.max(0, 1 - ca * ca));
  const u2x = ca * thx + sa * px, u2y = ca * thy + sa * py, u2z = ca * thz + sa * pz; // unit
  let v2x = d * thx - l1 * u2x, v2y = d * thy - l1 * u2y, v2z = d * thz - l1 * u2z;
  const lv = Math.hypot(v2x, v2y, v2z);
  v2x /= lv; v2y /= lv; v2z /= lv;

  // Each bone's frame (bone, hinge) turns onto its new one; the ankle takes the foot's rotation.
  frameRotation(ux / l1, uy / l1, uz / l1, nx, ny, nz, u2x, u2y, u2z, n2x, n2y, n2z);
  quatMul(q, QR, q, Q1, q, QF); // new thigh
  frameRotation(vx / l2, vy / l2, vz / l2, nx, ny, nz, v2x, v2y, v2z, n2x, n2y, n2z);
  quatMul(q, QR, q, Q2, q, QN); // new shin (QN is free again after frameRotation)
  if (rotation) for (let c = 0; c < 4; c++) q[Q3 + c] = rotation[rotationOffset + c]!;
  quatNormalize(q, Q3);
  quatNormalize(q, QF);
  quatNormalize(q, QN);
  quatMulConjA(q, R0, q, QF, q, QH);
  quatMulConjA(q, QF, q, QN, q, QK);
  quatMulConjA(q, QN, q, Q3, q, QA);
  let sum = 0;
  for (let c = QH; c < QA + 4; c++) sum += q[c]!;
  if (!Number.isFinite(sum)) return NaN;
  writeJoint(pose, jh, q, QH);
  writeJoint(pose, jk, q, QK);
  writeJoint(pose, ja, q, QA);
  return Math.abs(dist - d);
}

