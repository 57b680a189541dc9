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

/**
 * A foot is planted over a frame step while its sole is within PLANTED_HEIGHT of the ground in both
 * frames, or within PLANTED_LOW_HEIGHT in both while it moves slower than PLANTED_SPEED (a foot
 * resting a few centimetres up, on a lifted blend frame or a clip that hovers, still sticks to the
 * floor for a viewer). A planted interval starts only on a slow step, below PLANTED_SPEED: a heel
 * coming down fast (a captured walk's swing foot passes 2 cm over the floor at 3 m/s) has not
 * landed yet. Metres, m/s.
 */
export const PLANTED_HEIGHT = 0.025;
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

// Where a body's shape reaches lowest: motion/ground.ts (the import's ground contact uses it too).
import { bodyLowestY, frameLowestY } from '../motion/ground.ts';
export { bodyLowestY, frameLowestY };

/** Body-frame points of a shape's underside candidates: a box's 8 corners, a capsule's 2 segment ends (then less its radius). */
function solePoints(def: CharacterDefinition, b: number): { points: number[][]; radius: number } {
  const s = def.bodies[b]!.shape, c = s.center;
  if (s.kind === 'box') {
    const h = s.halfExtents;
    const points = [];
    for (let i = 0; i < 8; i++) points.push([c[0] + (i & 1 ? h[0] : -h[0]), c[1] + (i & 2 ? h[1] : -h[1]), c[2] + (i & 4 ? h[2] : -h[2])]);
    return { points, radius: 0 };
  }
  const k = s.axis === 'x' ? 0 : s.axis === 'y' ? 1 : 2;
  const a = [...c], e = [...c];
  a[k]! -= s.halfLength;
  e[k]! += s.halfLength;
  return { points: [a, e], radius: s.radius };
}

const _pt = new Float64Array(3);
/** _pt = the world position of body-frame point v of the body transform at offset t. */
function pointAt(bodies: ArrayLike<number>, t: number, v: number[]): void {
  const qx = bodies[t + 3]!, qy = bodies[t + 4]!, qz = bodies[t + 5]!, qw = bodies[t + 6]!;
  const vx = v[0]!, vy = v[1]!, vz = v[2]!;
  const tx = 2 * (qy * vz - qz * vy), ty = 2 * (qz * vx - qx * vz), tz = 2 * (qx * vy - qy * vx);
  _pt[0] = bodies[t]! + vx + qw * tx + (qy * tz - qz * ty);
  _pt[1] = bodies[t + 1]! + vy + qw * ty + (qz * tx - qx * tz);
  _pt[2] = bodies[t + 2]! + vz + qw * tz + (qx * ty - qy * tx);
}

/**
 * Largest horizontal slide (metres) of a planted foot over frames [from, to] of body transforms at
 * fps (planted: see PLANTED_HEIGHT; the step into `from` may start an interval, but only steps from
 * `from` on count). The slide is that of the sole's contact point: over each step, the point of the
 * sole lowest in the step's first frame (a foot rolling over its toe or heel does not slide). Each
 * planted interval reads the farthest the summed slide gets from zero (millimetre jitter back and
 * forth does not add up). `feet`: the support bodies to measure (default both). `dragged`: an
 * interval may start at any speed, so a foot that the blend drags across the ground from the first
 * frame on counts too (stepFeet's test of a slide; what a viewer sees as planted starts still).
 */
export function footSkate(def: CharacterDefinition, bodies: Float32Array, from: number, to: number, fps = 60, feet: readonly number[] = SUPPORT_BODIES, dragged = false): number {
  let worst = 0;
  for (const foot of feet) {
    const { points, radius } = solePoints(def, foot);
    let run: [number, number] | null = null;
    for (let k = Math.max(1, from); k <= to; k++) {
      const ta = (k - 1) * BODY_FRAME_STRIDE + foot * BODY_STRIDE, tb = ta + BODY_FRAME_STRIDE;
      let low = Infinity, lx = 0, lz = 0, lowB = Infinity, best = 0;
      for (let i = 0; i < points.length; i++) {
        pointAt(bodies, ta, points[i]!);
        if (_pt[1]! < low) {
          low = _pt[1]!; lx = _pt[0]!; lz = _pt[2]!; best = i;
        }
        pointAt(bodies, tb, points[i]!);
        lowB = Math.min(lowB, _pt[1]!);
      }
      pointAt(bodies, tb, points[best]!);
      const dx = _pt[0]! - lx, dz = _pt[2]! - lz;
      const speed = Math.hypot(dx, dz) * fps;
      const ya = low - radius, yb = lowB - radius;
      const down = (ya < PLANTED_HEIGHT && yb < PLANTED_HEIGHT) || (ya < PLANTED_LOW_HEIGHT && yb < PLANTED_LOW_HEIGHT && speed < PLANTED_SPEED);
      if (!down) {
        run = null;
        continue;
      }
      if (run === null) {
        if (speed >= PLANTED_SPEED && !dragged) continue;
        run = [0, 0];
      }
      if (k - 1 < from) continue;
      run[0] += dx;
      run[1] += dz;
      worst = Math.max(worst, Math.hypot(run[0], run[1]));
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
  /** The attacker's frames, as many as the recipient's; none for a game's own hit (respondToImpulse). */
  attackerPoses?: Float32Array;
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
  if (!Number.isInteger(n) || (ap && ap.length !== rp.length)) {
    throw new Error(`Burst.Quality: expected two tracks of whole frames of equal length, got ${rp.length} and ${ap?.length} floats (POSE_STRIDE ${POSE_STRIDE})`);
  }
  if (!(Number.isInteger(t0) && Number.isInteger(t1) && t0 >= 0 && t0 <= t1 && t1 < n)) {
    throw new Error(`Burst.Quality: transition frames [${t0}, ${t1}] are not inside the ${n} frames`);
  }
  let rb = input.recipientBodies;
  if (!rb) {
    rb = new Float32Array(n * BODY_FRAME_STRIDE);
    computeBodyTransforms(def, rp, n, rb);
  }
  let ab: Float32Array | null = null;
  if (ap) {
    ab = new Float32Array(n * BODY_FRAME_STRIDE);
    computeBodyTransforms(def, ap, n, ab);
  }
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
    characterPenetrationCm: ab ? characterPenetration(def, rb, ab, n) * 100 : 0,
    groundPenetrationCm: Math.max(groundPenetration(def, rb, n), ab ? groundPenetration(def, ab, n) : 0) * 100,
    footSkateCm: footSkate(def, rb, t0, t1, fps) * 100,
    comShift: [c1[0]! - c0[0]!, c1[1]! - c0[1]!, c1[2]! - c0[2]!],
    fell,
    activeTime: (t1 - t0) / fps - delay,
  };
}

