/**
 * Retargeting a parsed BVH onto the Burst character, by a joint-name map (bvh-maps.ts).
 *
 * Each mapped Burst body takes the global rotation of its BVH joint, relative to the two rigs' rest
 * poses, so a T-pose and an A-pose source give the same result:
 * - BVH rest pose: every channel zero; joint frames are then aligned with the file's world axes.
 * - F, the source character's rest "body frame": left = left hip - right hip, up = from the hip
 *   centre toward the chest, forward = left x up (Burst's rest frame is left +X, up +Y, forward +Z).
 * - For body b, Q_b = S_b F, where S_b is the shortest rotation taking b's Burst rest bone direction
 *   (as F places it) onto its BVH rest bone direction (toward the next joint on the way to the joint of
 *   b's child body; for
 *   hands and the head, toward their children or End Site; feet use only the horizontal part, as
 *   rest poses stand with flat feet). Q_b is Burst body b's rest frame as seen in the BVH rest pose.
 * - Then body b's world rotation at a frame is W G_j Q_b, with G_j the BVH joint's global rotation
 *   and W the change from the file's axes to Burst's (Y up; files with Z up are turned). Joint
 *   rotations follow as conj(parent) * child. Unmapped bodies keep their parent's rotation.
 * - The root (pelvis origin, the hip-joint centre) is the midpoint of the BVH thigh joints, scaled
 *   by Burst's leg length over the source's (rootScale "legs", the default: no foot sliding on
 *   Burst's shorter or longer legs) or by the file's units ("units": the actor's true travel).
 *
 * A first frame far from the rest of the clip (CMU's MotionBuilder-friendly conversions start with
 * a T-pose the converter added) is dropped, with a warning in `bvh.warnings`; see addedFirstFrame.
 *
 * Then the ground contact the retarget breaks is mended (ground.ts), unless `ground: "as-is"`.
 *
 * BVH position channels replace the joint's OFFSET components they name (root translation as
 * written by most tools); rotation channels multiply in the order listed.
 */
import { HUMANOID } from '../character/humanoid.ts';
import { BODY_COUNT, JOINT_COUNT, POSE_JOINT_ROT, POSE_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import { type Bvh, parseBvh, X_ROTATION, Z_POSITION } from './bvh-parse.ts';
import { type BvhMap, chooseBvhMap, resolveBvhMap } from './bvh-maps.ts';
import type { Clip } from './clip.ts';
import { makeClip } from './clip-ops.ts';
import { echo } from '../echo.ts';
import { quatAngleBetween, quatFromBasis, quatFromUnitVectors, quatMul, quatMulConjA, quatRotate } from './quat.ts';
import { dcos, dsin } from './dmath.ts';
import { keepGroundContact, type GroundContactReport } from './ground.ts';

export const BVH_UNITS = { m: 1, cm: 0.01, mm: 0.001, in: 0.0254 } as const;
export type BvhUnits = keyof typeof BVH_UNITS;

export interface RetargetOptions {
  /** Preset name, "auto" (default) or a user map. */
  map?: string | BvhMap;
  /** File units: "auto" (default, from the skeleton's height), a unit name, or metres per unit. */
  units?: 'auto' | BvhUnits | number;
  /** The file's up axis (default "y"). */
  up?: 'y' | 'z';
  /** "legs" (default) or "units", see above. */
  rootScale?: 'legs' | 'units';
  /** Clip name (default: the file name without folders and extension). */
  name?: string;
  /**
   * Keep a first frame that addedFirstFrame flags (default false: it is dropped, and a warning
   * naming the file is pushed onto the Bvh's warnings).
   */
  keepFirstFrame?: boolean;
  /** Clip source (default: the file name). */
  source?: string;
  /**
   * "contact" (default): mend the ground contact the retarget breaks (ground.ts keepGroundContact:
   * no body below the ground, a body lying down on it, arms turned out of it); "as-is": the
   * rotations and the scaled root exactly as retargeted.
   */
  ground?: 'contact' | 'as-is';
  /** Told what the ground contact changed (with ground "contact"). */
  onGroundContact?: (report: GroundContactReport) => void;
  def?: CharacterDefinition;
}

/** Burst body -> the body whose joint marks the end of its bone (-1: a leaf, see above). */
const BONE_CHILD = [-1, 2, 3, -1, 5, 6, -1, 8, 9, -1, 11, 12, -1, 14, 15, -1];
const FOOT = new Set([12, 15]);
const HEAD_OR_HAND_DIR: Record<number, [number, number, number]> = { 3: [0, 1, 0], 6: [0, -1, 0], 9: [0, -1, 0] };

/** Rest-pose world positions of every joint (3 floats each, file units): BVH offsets summed. */
export function bvhRestPositions(bvh: Bvh): Float64Array {
  const p = new Float64Array(3 * bvh.joints.length);
  bvh.joints.forEach((j, i) => {
    const q = j.parent;
    for (let k = 0; k < 3; k++) p[3 * i + k] = (q >= 0 ? p[3 * q + k]! : 0) + j.offset[k]!;
  });
  return p;
}

/**
 * Detects the file's units from the rest skeleton's height along `up` (joints and End Sites): under
 * 5 units tall is metres, under 500 centimetres, else millimetres. Files in inches or other units
 * need an explicit choice.
 */
export function detectBvhUnits(bvh: Bvh, up: 'y' | 'z' = 'y'): { units: BvhUnits; metresPerUnit: number; height: number } {
  const p = bvhRestPositions(bvh);
  const axis = up === 'y' ? 1 : 2;
  let lo = Infinity, hi = -Infinity;
  bvh.joints.forEach((j, i) => {
    const v = p[3 * i + axis]!;
    lo = Math.min(lo, v); hi = Math.max(hi, v);
    if (j.endSite) {
      const e = v + j.endSite[axis]!;
      lo = Math.min(lo, e); hi = Math.max(hi, e);
    }
  });
  const height = hi - lo;
  const units: BvhUnits = height < 5 ? 'm' : height < 500 ? 'cm' : 'mm';
  return { units, metresPerUnit: BVH_UNITS[units], height };
}

function dist(p: Float64Array, a: number, b: number): number {
  return Math.hypot(p[3 * a]! - p[3 * b]!, p[3 * a + 1]! - p[3 * b + 1]!, p[3 * a + 2]! - p[3 * b + 2]!);
}

/** Unit direction from joint j toward its children and End Site (their mean), or null. */
function leafDirection(bvh: Bvh, j: number): [number, number, number] | null {
  let x = 0, y = 0, z = 0;
  bvh.joints.forEach((c) => {
    if (c.parent === j) { x += c.offset[0]; y += c.offset[1]; z += c.offset[2]; }
  });
  const e = bvh.joints[j]!.endSite;
  if (e) { x += e[0]; y += e[1]; z += e[2]; }
  const n = Math.hypot(x, y, z);
  return n > 1e-9 ? [x / n, y / n, z / n] : null;
}

/**
 * The child of joint `from` on the way down to joint `to` (so the bone of `from` points at its own
 * child, not at a joint further along, which may sit off the bone's line); `to` itself when it is
 * not below `from`.
 */
function childToward(bvh: Bvh, from: number, to: number): number {
  for (let j = to; j >= 0; j = bvh.joints[j]!.parent) if (bvh.joints[j]!.parent === from) return j;
  return to;
}

function normalized(v: number[]): number[] {
  const n = Math.hypot(v[0]!, v[1]!, v[2]!);
  return [v[0]! / n, v[1]! / n, v[2]! / n];
}

/**
 * The rest alignment Q_b of every Burst body (4 floats each, BVH world), see the file comment.
 * Exported for tests and tools.
 */
export function bvhRestAlignment(bvh: Bvh, jb: Int32Array, def: CharacterDefinition = HUMANOID): Float64Array {
  const rp = bvhRestPositions(bvh);
  const L = jb[13]!, R = jb[10]!;
  const c = [0, 1, 2].map((k) => (rp[3 * L + k]! + rp[3 * R + k]!) / 2);
  const jl = bvh.joints[L]!, jr = bvh.joints[R]!;
  // A rest skeleton without a left-right axis or an up axis (all-zero OFFSETs) has no body frame.
  if (!(dist(rp, L, R) > 1e-6)) {
    throw new Error(`Burst.BVH: ${bvh.file}: line ${jl.line}: joints "${echo(jl.name)}" and "${echo(jr.name)}" (line ${jr.line}) share one rest position (check their OFFSETs): the skeleton has no left-right axis`);
  }
  const left = normalized([0, 1, 2].map((k) => rp[3 * L + k]! - rp[3 * R + k]!));
  const upJoint = jb[2]! >= 0 ? jb[2]! : jb[3]! >= 0 ? jb[3]! : jb[1]!;
  let up = upJoint >= 0 ? [0, 1, 2].map((k) => rp[3 * upJoint + k]! - c[k]!) : [0, 1, 0];
  const along = up[0]! * left[0]! + up[1]! * left[1]! + up[2]! * left[2]!;
  up = up.map((v, k) => v - along * left[k]!);
  if (!(Math.hypot(up[0]!, up[1]!, up[2]!) > 1e-6)) {
    const ju = bvh.joints[upJoint]!;
    throw new Error(`Burst.BVH: ${bvh.file}: line ${ju.line}: joint "${echo(ju.name)}" lies on the line through the thigh joints at rest (check the OFFSETs): the skeleton has no up axis`);
  }
  up = normalized(up);
  const fwd = [left[1]! * up[2]! - left[2]! * up[1]!, left[2]! * up[0]! - left[0]! * up[2]!, left[0]! * up[1]! - left[1]! * up[0]!];
  const F = new Float64Array(4);
  quatFromBasis(left, 0, up, 0, fwd, 0, F, 0);
  const Q = new Float64Array(4 * BODY_COUNT);
  const e = new Float64Array(3);
  const fe = new Float64Array(3);
  const d = new Float64Array(3);
  const s = new Float64Array(4);
  for (let b = 0; b < BODY_COUNT; b++) {
    Q.set(F, 4 * b);
    const j = jb[b]!;
    if (b === 0 || j < 0) continue;
    const child = BONE_CHILD[b]!;
    let dir: number[] | null = null;
    if (FOOT.has(b)) {
      e.set([0, 0, 1]);
      const t = leafDirection(bvh, j);
      if (t) {
        const u = t[0]! * up[0]! + t[1]! * up[1]! + t[2]! * up[2]!;
        const h = t.map((v, k) => v - u * up[k]!);
        if (Math.hypot(h[0]!, h[1]!, h[2]!) > 1e-6) dir = normalized(h);
      }
    } else if (child >= 0) {
      e.set(normalized(def.bodies[child]!.jointOffset));
      const cj = jb[child]! >= 0 ? childToward(bvh, j, jb[child]!) : -1;
      if (cj >= 0 && cj !== j && dist(rp, cj, j) > 1e-9) dir = normalized([0, 1, 2].map((k) => rp[3 * cj + k]! - rp[3 * j + k]!));
      else dir = leafDirection(bvh, j);
    } else {
      e.set(HEAD_OR_HAND_DIR[b]!);
      dir = leafDirection(bvh, j);
    }
    if (!dir) continue; // nothing to align with: keep F
    quatRotate(F, 0, e, 0, fe, 0);
    d.set(dir);
    quatFromUnitVectors(fe, 0, d, 0, s, 0);
    quatMul(s, 0, F, 0, Q, 4 * b);
  }
  return Q;
}

/** Retargets a parsed BVH onto the character (HUMANOID by default) as a new Clip. */
export function retargetBvh(bvh: Bvh, options: RetargetOptions = {}): Clip {
  const def = options.def ?? HUMANOID;
  const { map, name: mapName } = chooseBvhMap(bvh, options.map ?? 'auto');
  const jb = resolveBvhMap(bvh, map, mapName);
  const Q = bvhRestAlignment(bvh, jb, def);
  const up = options.up ?? 'y';
  // W: file axes to Burst's. Z up: -90 degrees about X takes +Z to +Y.
  const W = up === 'y' ? new Float64Array([0, 0, 0, 1]) : new Float64Array([-Math.SQRT1_2, 0, 0, Math.SQRT1_2]);
  const rp = bvhRestPositions(bvh);
  let metresPerUnit: number;
  const u = options.units ?? 'auto';
  if (u === 'auto') metresPerUnit = detectBvhUnits(bvh, up).metresPerUnit;
  else if (typeof u === 'number') metresPerUnit = u;
  else metresPerUnit = BVH_UNITS[u];
  if (!(metresPerUnit > 0)) throw new Error(`Burst.BVH: ${bvh.file}: units must be positive, got ${String(u)}`);
  let scale = metresPerUnit;
  if ((options.rootScale ?? 'legs') === 'legs') {
    const leg = (t: number, s: number, f: number) => dist(rp, jb[t]!, jb[s]!) + (jb[f]! >= 0 ? dist(rp, jb[s]!, jb[f]!) : 0);
    const source = (leg(10, 11, 12) + leg(13, 14, 15)) / 2;
    const own = Math.hypot(...def.bodies[11]!.jointOffset) + (jb[12]! >= 0 || jb[15]! >= 0 ? Math.hypot(...def.bodies[12]!.jointOffset) : 0);
    if (source > 1e-9) scale = own / source;
  }

  const nj = bvh.joints.length;
  const G = new Float64Array(4 * nj);
  const P = new Float64Array(3 * nj);
  const lq = new Float64Array(4);
  const t = new Float64Array(3);
  const gt = new Float64Array(3);
  const Rb = new Float64Array(4 * BODY_COUNT);
  const tmp = new Float64Array(4);
  const poses = new Float32Array(bvh.frameCount * POSE_STRIDE);
  const prev = new Float64Array(POSE_STRIDE);
  const cur = new Float64Array(POSE_STRIDE);
  const deg = Math.PI / 180;
  const motion = bvh.motion;
  for (let f = 0; f < bvh.frameCount; f++) {
    const base = f * bvh.channelCount;
    for (let j = 0; j < nj; j++) {
      const joint = bvh.joints[j]!;
      lq[0] = 0; lq[1] = 0; lq[2] = 0; lq[3] = 1;
      t[0] = joint.offset[0]; t[1] = joint.offset[1]; t[2] = joint.offset[2];
      const ch = joint.channels;
      for (let k = 0; k < ch.length; k++) {
        const code = ch[k]!;
        const v = motion[base + joint.channelStart + k]!;
        if (code <= Z_POSITION) {
          t[code] = v;
        } else {
          const h = (v * deg) / 2;
          const s = dsin(h), c = dcos(h);
          const x = lq[0]!, y = lq[1]!, z = lq[2]!, w = lq[3]!;
          // lq = lq * rotation about the channel's axis
          if (code === X_ROTATION) { lq[0] = w * s + x * c; lq[1] = y * c + z * s; lq[2] = z * c - y * s; lq[3] = w * c - x * s; }
          else if (code === X_ROTATION + 1) { lq[0] = x * c - z * s; lq[1] = w * s + y * c; lq[2] = z * c + x * s; lq[3] = w * c - y * s; }
          else { lq[0] = x * c + y * s; lq[1] = y * c - x * s; lq[2] = w * s + z * c; lq[3] = w * c - z * s; }
        }
      }
      const p = joint.parent;
      if (p < 0) {
        G.set(lq, 4 * j);
        P[3 * j] = t[0]!; P[3 * j + 1] = t[1]!; P[3 * j + 2] = t[2]!;
      } else {
        quatMul(G, 4 * p, lq, 0, G, 4 * j);
        quatRotate(G, 4 * p, t, 0, gt, 0);
        P[3 * j] = P[3 * p]! + gt[0]!; P[3 * j + 1] = P[3 * p + 1]! + gt[1]!; P[3 * j + 2] = P[3 * p + 2]! + gt[2]!;
      }
    }
    for (let b = 0; b < BODY_COUNT; b++) {
      const j = jb[b]!;
      if (j < 0) {
        Rb.set(Rb.subarray(4 * def.bodies[b]!.parent, 4 * def.bodies[b]!.parent + 4), 4 * b);
        continue;
      }
      quatMul(G, 4 * j, Q, 4 * b, tmp, 0);
      quatMul(W, 0, tmp, 0, Rb, 4 * b);
    }
    const L = jb[13]!, R = jb[10]!;
    for (let k = 0; k < 3; k++) t[k] = ((P[3 * L + k]! + P[3 * R + k]!) / 2) * scale;
    quatRotate(W, 0, t, 0, cur, 0);
    cur.set(Rb.subarray(0, 4), 3);
    for (let jj = 0; jj < JOINT_COUNT; jj++) {
      const b = jj + 1;
      quatMulConjA(Rb, 4 * def.bodies[b]!.parent, Rb, 4 * b, cur, POSE_JOINT_ROT + 4 * jj);
    }
    // Keep each quaternion in the hemisphere of the previous frame's (smooth for interpolation).
    for (let q = 3; q < POSE_STRIDE; q += 4) {
      if (f > 0 && prev[q]! * cur[q]! + prev[q + 1]! * cur[q + 1]! + prev[q + 2]! * cur[q + 2]! + prev[q + 3]! * cur[q + 3]! < 0) {
        cur[q] = -cur[q]!; cur[q + 1] = -cur[q + 1]!; cur[q + 2] = -cur[q + 2]!; cur[q + 3] = -cur[q + 3]!;
      }
    }
    prev.set(cur);
    poses.set(cur, f * POSE_STRIDE);
  }
  const rawFps = 1 / bvh.frameTime;
  const fps = Math.abs(rawFps - Math.round(rawFps)) < 0.01 ? Math.round(rawFps) : rawFps;
  const base = bvh.file.replace(/^.*[\\/]/, '').replace(/\.bvh$/i, '');
  const added = options.keepFirstFrame ? null : addedFirstFrame(poses, bvh.frameCount);
  if (added) {
    const r = (v: number) => ((v * 180) / Math.PI).toFixed(0);
    bvh.warnings.push(
      `Burst.BVH: ${bvh.file}: frame 0 is far from frame 1 (a joint turns ${r(added.jump)} deg between them, where 98 % of the later frames' steps are under ${r(added.rest)} deg): ` +
        `a pose the exporter added (CMU's conversions start with a T-pose); dropped`,
    );
  }
  const kept = added ? poses.slice(POSE_STRIDE) : poses;
  if ((options.ground ?? 'contact') === 'contact') {
    const report = keepGroundContact(def, kept, kept.length / POSE_STRIDE, fps);
    options.onGroundContact?.(report);
  } else if (options.ground !== 'as-is') {
    throw new Error(`Burst.BVH: ${bvh.file}: ground must be "contact" or "as-is", got ${String(options.ground)}`);
  }
  return makeClip(options.name ?? base, fps, kept, { source: options.source ?? bvh.file, def });
}

/** Largest rotation change (radians) of the root or any joint between frames a and b. */
function poseStep(poses: Float32Array, a: number, b: number): number {
  let m = 0;
  for (let q = 3; q < POSE_STRIDE; q += 4) m = Math.max(m, quatAngleBetween(poses, a * POSE_STRIDE + q, poses, b * POSE_STRIDE + q));
  return m;
}

/**
 * Whether frame 0 of retargeted poses was added by an exporter rather than captured (CMU's
 * MotionBuilder-friendly conversions put a T-pose there): its step to frame 1 is over 0.5 rad and
 * over 4 times the 98th percentile of the steps between later frames (a fall's fastest frames and
 * a wrist's flips are the top 2 %; CMU's T-pose frames jump 81 to 162 degrees where that
 * percentile is 5 to 12). Returns the step and that percentile (radians), or null. Needs 4 frames.
 */
export function addedFirstFrame(poses: Float32Array, frameCount: number): { jump: number; rest: number } | null {
  if (frameCount < 4) return null;
  const jump = poseStep(poses, 0, 1);
  if (!(jump > 0.5)) return null;
  const steps = new Float64Array(frameCount - 2);
  for (let f = 1; f + 1 < frameCount; f++) steps[f - 1] = poseStep(poses, f, f + 1);
  steps.sort();
  const rest = steps[Math.min(steps.length - 1, Math.floor(steps.length * 0.98))]!;
  return jump > 4 * rest ? { jump, rest } : null;
}

/** Parses BVH text and retargets it: the whole import of one file. */
export function bvhToClip(text: string, file: string, options: RetargetOptions = {}): Clip {
  return retargetBvh(parseBvh(text, file), options);
}

