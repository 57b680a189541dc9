/**
 * Foot locking for the final blend (the paper, section 5: "Inverse kinematics could alleviate this
 * constraint"): a foot that is planted over a run of frames is held at one anchor by solving a
 * two-bone IK for its leg in every frame of the run.
 *
 * Frames: world, metres, Y up, right-handed; quaternions (x, y, z, w); poses in the POSE layout of
 * ../character/layout.ts. A leg is the hip joint (pelvis to thigh), the knee (thigh to shin) and
 * the ankle (shin to foot); the IK target is the ankle joint, the foot body's frame origin.
 * Nothing here allocates per frame: scratch lives at module level, as three.js does it.
 */
import { BODY_FRAME_STRIDE, BODY_STRIDE, POSE_JOINT_ROT, POSE_ROOT_POS, POSE_ROOT_ROT, POSE_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import { computeBodyTransforms } from '../motion/fk.ts';
import { quatFromBasis, quatMul, quatMulConjA, quatMulConjB, quatNormalize, type Num } from '../motion/quat.ts';
import { bodyLowestY } from './quality.ts';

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
const MIN_FORWARD_BEND = Math.sin((2 * Math.PI) / 180);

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
 * Writes into _q[QR..] the rotation taking the orthonormal frame (e, n, e x n) to (e2, n2, e2 x n2):
 * e and n are unit vectors (n is orthogonalised against e here), e2 and n2 orthonormal.
 */
function frameRotation(
  ex: number, ey: number, ez: number, nx: number, ny: number, nz: number,
  fx: number, fy: number, fz: number, mx: number, my: number, mz: number,
): void {
  const b = _b;
  let d = nx * ex + ny * ey + nz * ez;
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
  quatFromBasis(b, 0, b, 3, b, 6, _q, QB);
  d = mx * fx + my * fy + mz * fz;
  mx -= d * fx; my -= d * fy; mz -= d * fz;
  l = Math.hypot(mx, my, mz);
  mx /= l; my /= l; mz /= l;
  b[0] = fx; b[1] = fy; b[2] = fz;
  b[3] = mx; b[4] = my; b[5] = mz;
  b[6] = fy * mz - fz * my; b[7] = fz * mx - fx * mz; b[8] = fx * my - fy * mx;
  quatFromBasis(b, 0, b, 3, b, 6, _q, QN);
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
  if (d > start) d = zone > 1e-9 ? start + zone * (1 - Math.exp(-(d - start) / zone)) : start;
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

/** Options of lockFeet; every length in metres, every speed in m/s. */
export interface FootLockOptions {
  /** Frame rate of the run, frames per second (for the foot's speed). */
  fps: number;
  /** Height of the ground plane, y. Default 0. */
  groundY?: number;
  /** A foot is down while its sole (bodyLowestY of the foot body) is lower than this above the ground. Default 0.03. */
  plantHeight?: number;
  /** A planted run starts where a down foot's ankle moves slower than this (horizontal, central difference). Default 0.5. */
  plantSpeed?: number;
  /**
   * A planted run goes on while the foot stays down and its ankle below this speed, default 1.5: a
   * foot the blend drags along, or one rolling off its toes, is still planted (a swing foot passing
   * low runs at 2-3 m/s).
   */
  releaseSpeed?: number;
  /** Shorter planted runs are left alone, frames. Default 2. */
  minFrames?: number;
  /**
   * Fewest frames over which a lock eases in and out, default 4 (67 ms at 60 fps): the correction
   * fades over the swing frames just before a planted run and just after it (smoothstep), so the
   * foot lands on its anchor and leaves from it without a pop. A large correction fades over more
   * frames (see easeSpeed). Where there are fewer free frames it fades over those; where there are
   * none before a run (frame 0 kept and the run starting at frame 1), over its own first frames.
   */
  easeFrames?: number;
  /**
   * Where the free frames allow, an ease lasts long enough that the fading correction adds at most
   * this speed to the foot, m/s. Default 1.
   */
  easeSpeed?: number;
  /** Soft reach zone of the IK (see twoBoneIk). Default IK_SOFTNESS. */
  softness?: number;
  /**
   * Leave frame 0 exactly as it is too (as frame frames - 1 always is), with a lock there easing in
   * from it. Set it when frame 0 must match a frame before the run. Default false: a foot planted
   * from frame 0 is held at its anchor from frame 0 on.
   */
  keepFirstFrame?: boolean;
  /**
   * Poses to find the planted runs in (frames poses, the same layout), e.g. the found clip placed
   * over the transition, whose feet are planted where its capture was. Default: `poses` itself. The
   * anchors always come from `poses`.
   */
  detectFrom?: Float32Array;
}

/** What lockFeet did, for the caller to report. */
export interface FootLockResult {
  /** Frames inside locked runs, per foot: [right, left] (the order of SUPPORT_BODIES). */
  lockedFrames: [number, number];
  /** Largest ankle correction asked of the IK, metres (0 if nothing was locked). */
  maxCorrection: number;
  /** Largest distance by which an ankle fell short of its target (leg too short), metres. */
  maxShortfall: number;
}

// A foot's state in a frame: free; low but not slow; low and slow; held in a run (its floor is the run's).
const FREE = 0, LOW = 1, SLOW = 2, HELD = 3;

/** A planted foot's up axis has at least this world y (cos 60 degrees). */
const PLANT_MIN_UP = 0.5;

const LEGS: readonly Leg[] = ['right', 'left'];

export const FOOT_LOCK_DEFAULTS = { groundY: 0, plantHeight: 0.03, plantSpeed: 0.5, releaseSpeed: 1.5, minFrames: 2, easeFrames: 4, easeSpeed: 1, softness: IK_SOFTNESS, keepFirstFrame: false };

// Per-call scratch, grown as needed: body transforms of the run (and of detectFrom), and per frame
// the correction (dx, dy, dz, dyaw) of one foot.
let _bodies = new Float64Array(0);
let _detect = new Float64Array(0);
let _corr = new Float64Array(0);
let _planted = new Uint8Array(0);
const _target = new Float64Array(3);
const _rot = new Float64Array(4);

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
function contactStep(def: CharacterDefinition, bodies: Float64Array, foot: number, from: number, to: number, corr: Float64Array): void {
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
    const c = Math.cos(corr[4 * f + 3]!), sn = Math.sin(corr[4 * f + 3]!);
    const px = bodies[t]! + corr[4 * f]! + wx * c + wz * sn, pz = bodies[t + 2]! + corr[4 * f + 2]! - wx * sn + wz * c;
    // side 0: the point in the corrected `from`; side 1: where the uncorrected ankle of `to` puts it.
    if (side === 0) { x = px; z = pz; } else { x -= px - corr[4 * f]!; z -= pz - corr[4 * f + 2]!; }
  }
  corr[4 * to] = x;
  corr[4 * to + 2] = z;
}

function heading(bodies: Float64Array, o: number): number {
  // The foot's rotation about world Y (swing-twist): 2 atan2(qy, qw).
  return 2 * Math.atan2(bodies[o + 4]!, bodies[o + 6]!);
}

function wrapPi(a: number): number {
  return a - 2 * Math.PI * Math.round(a / (2 * Math.PI));
}

/**
 * Frames to fade frame f's correction over: at least `ease`, and enough that the smoothstep fade
 * (steepest slope 1.5 / (n + 1) a frame) moves the ankle by at most `speed` (m/s).
 */
function easeLength(corr: Float64Array, f: number, ease: number, speed: number, fps: number): number {
  const c = Math.hypot(corr[4 * f]!, corr[4 * f + 1]!, corr[4 * f + 2]!);
  return Math.max(ease, speed > 0 ? Math.ceil((1.5 * c * fps) / speed) - 1 : ease);
}

function smooth(t: number): number {
  return t * t * (3 - 2 * t);
}

/**
 * Holds the planted feet of a run of `frames` poses (frame-major, POSE_STRIDE floats each) still,
 * in place. A foot counts as down in a frame while its sole is low (options.plantHeight) and the
 * foot upright (its up axis within 60 degrees of world up: a foot lying on its side in a roll has
 * no heading to hold). A planted run starts on a down frame where the ankle is slow
 * (options.plantSpeed) and goes on while the foot stays down and below options.releaseSpeed; runs
 * shorter than options.minFrames are left alone. Each run is held at one anchor: which way the
 * foot points (its rotation about world Y) and where it stands, at the run's last frame if the run
 * reaches frame frames - 1 or stops one short of it (so the end stays exact), otherwise at its
 * first frame. "Where it stands" is the sole's contact point (its lowest point at each step's
 * first frame), which does not move over any step of the run: a foot carried along by the root
 * stays put, a foot rolling onto its toes rolls. Each frame keeps its own ankle height and foot
 * tilt, raised where its sole is below the ground (or, for an anchor at the end, below the anchor
 * frame's sole if that is lower, as the captured clips' soles are in places). twoBoneIk then moves
 * the leg there. The corrections ease in and out (options.easeFrames, options.easeSpeed) in the
 * free frames around each run.
 *
 * Guarantees: frame frames - 1 is not written (bit-identical), nor frame 0 with keepFirstFrame; only
 * the hip, knee and ankle rotations of the locked legs change, never the root or another joint;
 * every written rotation is a unit quaternion in the hemisphere of the one it replaces, and a
 * frame whose solution would not be finite is left as it is. Deterministic; allocates only to grow
 * its module-level scratch.
 */
export function lockFeet(def: CharacterDefinition, poses: Float32Array, frames: number, options: FootLockOptions): FootLockResult {
  const o = { ...FOOT_LOCK_DEFAULTS, ...options };
  const result: FootLockResult = { lockedFrames: [0, 0], maxCorrection: 0, maxShortfall: 0 };
  if (!(o.fps > 0)) throw new Error(`Burst.Feet: lockFeet: fps must be positive, got ${o.fps}`);
  if (frames * POSE_STRIDE > poses.length) throw new Error(`Burst.Feet: lockFeet: poses hold ${poses.length} floats, need ${frames * POSE_STRIDE} for ${frames} frames`);
  if (o.detectFrom && frames * POSE_STRIDE > o.detectFrom.length) {
    throw new Error(`Burst.Feet: lockFeet: detectFrom holds ${o.detectFrom.length} floats, need ${frames * POSE_STRIDE}`);
  }
  if (frames < 2) return result;
  const n = frames * BODY_FRAME_STRIDE;
  if (_bodies.length < n) { _bodies = new Float64Array(n); _detect = new Float64Array(n); }
  if (_corr.length < 4 * frames) { _corr = new Float64Array(4 * frames); _planted = new Uint8Array(frames); }
  const bodies = _bodies, corr = _corr, planted = _planted;
  computeBodyTransforms(def, poses, frames, bodies);
  let det = bodies;
  if (o.detectFrom) {
    computeBodyTransforms(def, o.detectFrom, frames, _detect);
    det = _detect;
  }
  const first = o.keepFirstFrame ? 1 : 0;
  const last = frames - 1;
  const ease = Math.max(0, Math.floor(o.easeFrames));
  const ground = o.groundY;

  for (let li = 0; li < 2; li++) {
    const leg = LEGS[li]!;
    const foot = LEG_PARTS[leg].foot;
    const fo = foot * BODY_STRIDE;
    for (let k = 0; k < frames; k++) {
      const a = Math.max(0, k - 1), b = Math.min(last, k + 1);
      const pa = a * BODY_FRAME_STRIDE + fo, pb = b * BODY_FRAME_STRIDE + fo;
      const speed = (Math.hypot(det[pb]! - det[pa]!, det[pb + 2]! - det[pa + 2]!) * o.fps) / (b - a);
      // World y of the foot's up axis: row 1, column 1 of its rotation.
      const pk = k * BODY_FRAME_STRIDE + fo;
      const qx = det[pk + 3]!, qz = det[pk + 5]!;
      const upright = 1 - 2 * (qx * qx + qz * qz) > PLANT_MIN_UP;
      const low = k >= first && upright && bodyLowestY(def, det, k * BODY_FRAME_STRIDE, foot) < ground + o.plantHeight;
      planted[k] = !low || !(speed < o.releaseSpeed) ? FREE : speed < o.plantSpeed ? SLOW : LOW;
    }
    corr.fill(0, 0, 4 * frames);
    let prevEnd = first - 1; // the last frame the previous run (or a fixed frame 0) holds
    let k = first;
    while (k < frames) {
      // A run starts on a slow frame (a foot still coming down fast has not landed yet) and goes
      // on while the sole stays low and the foot below releaseSpeed.
      if (planted[k] !== SLOW) { k++; continue; }
      const s = k;
      while (k < frames && planted[k] !== FREE) k++;
      const e = k - 1;
      if (e - s + 1 < o.minFrames) continue;
      result.lockedFrames[li] += e - s + 1;
      for (let f = s; f <= e; f++) planted[f] = HELD;
      // Anchored at the end if the run reaches the last frame, or stops one short of it (the
      // correction would have to vanish at the very next frame: anchoring there makes it nil).
      const atEnd = e >= last - 1;
      const ao = (atEnd ? e : s) * BODY_FRAME_STRIDE;
      // The anchor fixes where the foot stands and which way it points. Its height stays each
      // frame's own, raised where the sole would be below the ground (or, anchored at the end,
      // below the anchor frame's own sole if that is lower).
      const floor = atEnd ? Math.min(ground, bodyLowestY(def, bodies, ao, foot)) : ground;
      const yaw = heading(bodies, ao + fo);
      for (let f = s; f <= e; f++) {
        const bo = f * BODY_FRAME_STRIDE;
        // Turning about Y leaves heights alone, so the sole stays where it is in height.
        corr[4 * f + 1] = Math.max(0, floor - bodyLowestY(def, bodies, bo, foot));
        corr[4 * f + 3] = wrapPi(yaw - heading(bodies, bo + fo));
      }
      // Where it stands: the sole's contact point (its lowest point at a step's first frame) does
      // not move over any step of the run, so a foot rolling onto its toes rolls, its ankle rising
      // and moving on, while a foot carried along by the root stays put. Integrated from the anchor.
      corr[4 * (atEnd ? e : s)] = 0;
      corr[4 * (atEnd ? e : s) + 2] = 0;
      if (atEnd) {
        for (let f = e; f > s; f--) contactStep(def, bodies, foot, f, f - 1, corr);
      } else {
        for (let f = s; f < e; f++) contactStep(def, bodies, foot, f, f + 1, corr);
      }
      // Ease in over the free frames before the run, out over those after it (to the next run, or
      // to the last frame, which stays as it is).
      let next = k;
      while (next < frames && planted[next] !== SLOW) next++;
      const nextStart = next < frames ? next : last;
      const before = Math.min(easeLength(corr, s, ease, o.easeSpeed, o.fps), s - prevEnd - 1);
      for (let j = 1; j <= before; j++) {
        const w = smooth(1 - j / (before + 1));
        for (let c = 0; c < 4; c++) corr[4 * (s - j) + c]! += w * corr[4 * s + c]!;
      }
      if (s > 0 && before === 0 && ease > 0) {
        // A fixed frame right before the run: ease in over the run's first frames instead.
        for (let f = s; f <= Math.min(e, s + ease - 1); f++) {
          const w = smooth((f - s + 1) / (ease + 1));
          for (let c = 0; c < 4; c++) corr[4 * f + c]! *= w;
        }
      }
      if (!atEnd) {
        const after = Math.min(easeLength(corr, e, ease, o.easeSpeed, o.fps), nextStart - e - 1);
        for (let j = 1; j <= after; j++) {
          const w = smooth(1 - j / (after + 1));
          for (let c = 0; c < 4; c++) corr[4 * (e + j) + c]! += w * corr[4 * e + c]!;
        }
      }
      prevEnd = e;
    }

    for (let f = first; f < last; f++) {
      const dx = corr[4 * f]!, dz = corr[4 * f + 2]!, dyaw = corr[4 * f + 3]!;
      let dy = corr[4 * f + 1]!;
      if (dx === 0 && dy === 0 && dz === 0 && dyaw === 0) continue;
      const bo = f * BODY_FRAME_STRIDE;
      if (planted[f] !== HELD) {
        // An eased frame outside a run must not be pushed into the ground either.
        const sole = bodyLowestY(def, bodies, bo, foot);
        if (sole + dy < Math.min(ground, sole)) dy = Math.min(ground, sole) - sole;
      }
      _target[0] = bodies[bo + fo]! + dx;
      _target[1] = bodies[bo + fo + 1]! + dy;
      _target[2] = bodies[bo + fo + 2]! + dz;
      // The foot's rotation turned by dyaw about world Y: (0, sin, 0, cos) * q.
      const sh = Math.sin(dyaw / 2), ch = Math.cos(dyaw / 2);
      const qx = bodies[bo + fo + 3]!, qy = bodies[bo + fo + 4]!, qz = bodies[bo + fo + 5]!, qw = bodies[bo + fo + 6]!;
      _rot[0] = ch * qx + sh * qz;
      _rot[1] = ch * qy + sh * qw;
      _rot[2] = ch * qz - sh * qx;
      _rot[3] = ch * qw - sh * qy;
      const short = twoBoneIk(def, poses, f * POSE_STRIDE, leg, _target, 0, _rot, 0, o.softness);
      if (Number.isNaN(short)) continue;
      result.maxCorrection = Math.max(result.maxCorrection, Math.hypot(dx, dy, dz));
      result.maxShortfall = Math.max(result.maxShortfall, short);
    }
  }
  return result;
}
