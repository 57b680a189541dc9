/**
 * Foot locking for the final blend (the paper, section 5: "Inverse kinematics could alleviate this
 * constraint"): a foot that is planted over a run of frames is held at one anchor by solving a
 * two-bone IK (ik.ts) for its leg in every frame of the run.
 *
 * Frames: world, metres, Y up, right-handed; quaternions (x, y, z, w); poses in the POSE layout of
 * ../character/layout.ts. A leg is the hip joint (pelvis to thigh), the knee (thigh to shin) and
 * the ankle (shin to foot); the IK target is the ankle joint, the foot body's frame origin.
 * Nothing here allocates per frame: scratch lives at module level, as three.js does it.
 */
import { BODY_FRAME_STRIDE, BODY_STRIDE, POSE_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import { computeBodyTransforms } from '../motion/fk.ts';
import { bodyLowestY } from './quality.ts';
import { IK_SOFTNESS, LEG_PARTS, twoBoneIk, type Leg } from './ik.ts';
import { datan2, dcos, dsin } from '../motion/dmath.ts';
import { contactStep, slideAlong } from './foot-contact.ts';

export { IK_SOFTNESS, LEG_PARTS, twoBoneIk, type Leg } from './ik.ts';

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
  /**
   * A foot down at frame 0 (there, and on every frame after it while it stays down and below
   * releaseSpeed) counts as planted however fast it starts (plantSpeed does not apply), in a run
   * that starts at frame 0 and is anchored there, the only run locked (frame 0 is
   * not written, keepFirstFrame or not), then eases out once the foot lifts: a foot that stood
   * before the run stays where it stood until it leaves the ground, instead of gliding as the blend
   * drags it toward the found clip's. Default false.
   */
  holdFromStart?: boolean;
  /**
   * Poses of the physics under the result (frames poses, the same layout), e.g. simulation 2 over
   * the transition: a run anchored at its start slides with this track's foot, step by step, while
   * that foot is down (its sole's contact point's slide, as the anchor's). The physics' own slip on
   * the ground (Coulomb friction, the paper's "physically based slipping") then shows in the
   * result, and only the blend's kinematic drag is held. Default: none (the anchor stays put).
   */
  slideWith?: Float32Array;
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

export const FOOT_LOCK_DEFAULTS = { groundY: 0, plantHeight: 0.03, plantSpeed: 0.5, releaseSpeed: 1.5, minFrames: 2, easeFrames: 4, easeSpeed: 1, softness: IK_SOFTNESS, keepFirstFrame: false, holdFromStart: false };

// Per-call scratch, grown as needed: body transforms of the run (and of detectFrom), and per frame
// the correction (dx, dy, dz, dyaw) of one foot.
let _bodies = new Float64Array(0);
let _detect = new Float64Array(0);
let _slide = new Float64Array(0);
let _corr = new Float64Array(0);
let _planted = new Uint8Array(0);
const _target = new Float64Array(3);
const _rot = new Float64Array(4);

function heading(bodies: Float64Array, o: number): number {
  // The foot's rotation about world Y (swing-twist): 2 atan2(qy, qw).
  return 2 * datan2(bodies[o + 4]!, bodies[o + 6]!);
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

/** A plant found in other poses (options.detectFrom) holds a frame only while the leg falls short of its anchor by at most this, metres. */
export const DETECT_REACH = 0.03;
const _probe = new Float32Array(POSE_STRIDE);

/** The foot's target at frame f (into _target, _rot): its place moved by the frame's correction, its rotation turned by the correction's yaw about world Y; `dy` in place of the correction's height. */
function footTarget(bodies: Float64Array, f: number, fo: number, corr: Float64Array, dy = corr[4 * f + 1]!): void {
  const bo = f * BODY_FRAME_STRIDE;
  _target[0] = bodies[bo + fo]! + corr[4 * f]!;
  _target[1] = bodies[bo + fo + 1]! + dy;
  _target[2] = bodies[bo + fo + 2]! + corr[4 * f + 2]!;
  // The foot's rotation turned by dyaw about world Y: (0, sin, 0, cos) * q.
  const dyaw = corr[4 * f + 3]!;
  const sh = dsin(dyaw / 2), ch = dcos(dyaw / 2);
  const qx = bodies[bo + fo + 3]!, qy = bodies[bo + fo + 4]!, qz = bodies[bo + fo + 5]!, qw = bodies[bo + fo + 6]!;
  _rot[0] = ch * qx + sh * qz;
  _rot[1] = ch * qy + sh * qw;
  _rot[2] = ch * qz - sh * qx;
  _rot[3] = ch * qw - sh * qy;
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
  if (o.slideWith && frames * POSE_STRIDE > o.slideWith.length) {
    throw new Error(`Burst.Feet: lockFeet: slideWith holds ${o.slideWith.length} floats, need ${frames * POSE_STRIDE}`);
  }
  if (frames < 2) return result;
  const n = frames * BODY_FRAME_STRIDE;
  if (_bodies.length < n) { _bodies = new Float64Array(n); _detect = new Float64Array(n); _slide = new Float64Array(n); }
  if (_corr.length < 4 * frames) { _corr = new Float64Array(4 * frames); _planted = new Uint8Array(frames); }
  const bodies = _bodies, corr = _corr, planted = _planted;
  computeBodyTransforms(def, poses, frames, bodies);
  let det = bodies;
  if (o.detectFrom) {
    computeBodyTransforms(def, o.detectFrom, frames, _detect);
    det = _detect;
  }
  if (o.slideWith) computeBodyTransforms(def, o.slideWith, frames, _slide);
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
      const low = (k >= first || o.holdFromStart) && upright && bodyLowestY(def, det, k * BODY_FRAME_STRIDE, foot) < ground + o.plantHeight;
      planted[k] = !low || !(speed < o.releaseSpeed) ? FREE : speed < o.plantSpeed ? SLOW : LOW;
    }
    if (o.holdFromStart) {
      // Only the run from frame 0, however fast it starts; no run after it.
      let k = 0;
      for (; k < frames && planted[k] !== FREE; k++) planted[k] = k === 0 ? SLOW : LOW;
      for (; k < frames; k++) if (planted[k] === SLOW) planted[k] = LOW;
    }
    corr.fill(0, 0, 4 * frames);
    let prevEnd = first - 1; // the last frame the previous run (or a fixed frame 0) holds
    let k = o.holdFromStart ? 0 : first;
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
        if (o.slideWith) slideAlong(def, _slide, foot, s, e, ground + o.plantHeight, corr);
      }
      // A plant found in other poses (the found clip) holds the foot only where the leg reaches
      // its anchor: away from it the blend's body may stand elsewhere (a runner blended into a
      // get-up reached for the clip's feet a metre off and lifted both soles 41 cm off the floor).
      let rs = s, re = e;
      if (o.detectFrom) {
        const from = atEnd ? e : s, dir = atEnd ? -1 : 1;
        let f = from;
        for (; f >= s && f <= e; f += dir) {
          footTarget(bodies, f, fo, corr);
          _probe.set(poses.subarray(f * POSE_STRIDE, (f + 1) * POSE_STRIDE));
          if (!(twoBoneIk(def, _probe, 0, leg, _target, 0, _rot, 0, o.softness) <= DETECT_REACH)) break;
        }
        if (atEnd) rs = f + 1;
        else re = f - 1;
        for (let j = s; j <= e; j++) {
          if (j >= rs && j <= re) continue;
          planted[j] = FREE;
          corr.fill(0, 4 * j, 4 * j + 4);
        }
        if (re - rs + 1 < o.minFrames) {
          for (let j = rs; j <= re; j++) planted[j] = FREE;
          corr.fill(0, 4 * s, 4 * (e + 1));
          result.lockedFrames[li] -= e - s + 1;
          continue;
        }
        result.lockedFrames[li] -= e - s + 1 - (re - rs + 1);
      }
      // Ease in over the free frames before the run, out over those after it (to the next run, or
      // to the last frame, which stays as it is).
      let next = k;
      while (next < frames && planted[next] !== SLOW) next++;
      const nextStart = next < frames ? next : last;
      const before = Math.min(easeLength(corr, rs, ease, o.easeSpeed, o.fps), rs - prevEnd - 1);
      for (let j = 1; j <= before; j++) {
        const w = smooth(1 - j / (before + 1));
        for (let c = 0; c < 4; c++) corr[4 * (rs - j) + c]! += w * corr[4 * rs + c]!;
      }
      if (rs > 0 && before === 0 && ease > 0) {
        // A fixed frame right before the run: ease in over the run's first frames instead.
        for (let f = rs; f <= Math.min(re, rs + ease - 1); f++) {
          const w = smooth((f - rs + 1) / (ease + 1));
          for (let c = 0; c < 4; c++) corr[4 * f + c]! *= w;
        }
      }
      if (!atEnd || re < e) {
        const after = Math.min(easeLength(corr, re, ease, o.easeSpeed, o.fps), nextStart - re - 1);
        for (let j = 1; j <= after; j++) {
          const w = smooth(1 - j / (after + 1));
          for (let c = 0; c < 4; c++) corr[4 * (re + j) + c]! += w * corr[4 * re + c]!;
        }
      }
      prevEnd = re;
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
      footTarget(bodies, f, fo, corr, dy);
      const short = twoBoneIk(def, poses, f * POSE_STRIDE, leg, _target, 0, _rot, 0, o.softness);
      if (Number.isNaN(short)) continue;
      result.maxCorrection = Math.max(result.maxCorrection, Math.hypot(dx, dy, dz));
      result.maxShortfall = Math.max(result.maxShortfall, short);
    }
  }
  return result;
}
