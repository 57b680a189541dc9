/**
 * An audit of response results from their frames alone (result.recipient.poses and
 * result.attacker.poses), with its own simple code: it never reads result.quality nor calls the
 * library's quality functions, so the grid test (tests/wasm/quality-grid.test.ts) and the quality
 * benchmark (quality.bench.ts) check the pipeline against what a viewer sees, not against the
 * figures it reports about itself. The rules are issue 10's.
 *
 * Units: metres, seconds, m/s, rad/s; centimetres where a name ends in Cm. World Y up.
 */
import { BODY_COUNT, BODY_FRAME_STRIDE, BODY_STRIDE, JOINT_COUNT, JOINT_NAMES, POSE_JOINT_ROT, POSE_ROOT_ROT, POSE_STRIDE, SUPPORT_BODIES } from '../src/core/character/layout.ts';
import type { CharacterDefinition } from '../src/core/character/types.ts';
import type { Clip, MotionLibrary } from '../src/core/motion/clip.ts';
import { centreOfMass, computeBodyTransforms } from '../src/core/motion/fk.ts';
import { computeResponse, type ResponseContext } from '../src/core/response/pipeline.ts';
import { capsuleProxies, deepestOverlap, worldSegments } from '../src/core/response/proxies.ts';
import { PLANTED_HEIGHT, PLANTED_LOW_HEIGHT, PLANTED_SPEED } from '../src/core/response/quality.ts';
import { placeScene, trackPoses } from '../src/core/response/scene.ts';
import { SEGMENT, type ResponseResult, type Scenario } from '../src/core/response/types.ts';

/** Issue 10's thresholds. */
export const RULES = {
  /** How long after the impact the push away is measured, seconds. */
  pushTime: 0.5,
  /** Over the first pushSpeedTime after the impact the centre of mass's speed away is measured, seconds. */
  pushSpeedTime: 0.25,
  /** No recipient joint faster than this between output frames of the transition (unless the found clip's own frames are), rad/s. */
  maxJointSpeed: 40,
  /** No recipient root faster than this inside the transition (unless the found clip's own frames are), m/s. */
  maxRootSpeed: 5,
  /** No body of either character deeper below the ground, anywhere in the result, cm. */
  maxGroundPenetrationCm: 2,
  /** The two characters' capsule proxies interpenetrate by no more, anywhere in the result, cm. */
  maxCharacterPenetrationCm: 2,
  /** Median over the grid of the planted-foot slide in the transition, cm. */
  maxFootSkateMedianCm: 5,
  /** The output's centre of mass leaves simulation 2's by no more over the transition, cm. */
  maxDepartureCm: 15,
  /** Where simulation 2's body touches the ground (its lowest point under 1 cm), the output's lowest point is no higher, cm. */
  maxFloatCm: 3,
  /** Delay 0.1 vs 0.3 and friction 0.2 vs 1.0 differ by more than this in displacement or foot slip, cm. */
  minVariantDifferenceCm: 5,
  /** The low friction of the friction pair (its Coulomb bound, FrameAudit.frictionBoundCm). */
  lowFriction: 0.2,
  /** The ground force is read from simulation 2's centre of mass from this long after the impact on (the strike's contact over), seconds. */
  frictionBoundFrom: 0.1,
} as const;

/** What the audit finds in one result. Figures that need an impact are NaN for a miss. */
export interface FrameAudit {
  scenario: Required<Scenario>;
  contact: boolean;
  fps: number;
  frameCount: number;
  /** Transition frames [t0, t1] (the last is the found clip's first); -1 for a miss. */
  t0: number;
  t1: number;
  /** Transition length and that minus the delay, seconds. */
  transitionTime: number;
  activeTime: number;
  /**
   * Horizontal distance from the attacker's root at the impact (its frame in the result) at
   * pushTime after the impact, in the result minus in the no-hit counterfactual: root, and
   * centre of mass, metres (> 0: pushed away).
   */
  pushAwayRoot: number;
  pushAwayCom: number;
  /** The centre of mass's push away over the first pushSpeedTime, divided by it, m/s. */
  pushSpeedCom: number;
  /** The recipient's root and centre of mass (x, z) at pushTime after the impact, for comparing variants. */
  rootAtPush: [number, number];
  comAtPush: [number, number];
  /**
   * Every body's world position (x, y, z; 16 bodies a frame) over the frames from the impact to
   * RULES.pushTime after it, what a viewer sees of the posture (empty for a miss).
   */
  bodyPlaces: Float32Array;
  /** Fastest recipient rotation (root or joint) between consecutive frames t0 .. t1 + 1, rad/s, and which. */
  peakJointSpeed: number;
  peakJoint: string;
  /** Fastest recipient root between the same frames, m/s. */
  peakRootSpeed: number;
  /** The same two over the found clip's own consecutive frames (at its own rate); 0 for a miss. */
  clipPeakJointSpeed: number;
  clipPeakRootSpeed: number;
  /** Deepest below y = 0 of any body, exact shapes, every frame: either character, and which one. */
  groundPenetrationCm: number;
  groundPenetrationWho: 'recipient' | 'attacker' | 'none';
  /** Deepest overlap of the two characters' capsule proxies over every frame, cm, and the frame. */
  characterPenetrationCm: number;
  characterPenetrationFrame: number;
  /** Largest slide of a planted recipient foot over frames [t0, t1], cm (planted as quality.ts defines it): what a viewer sees slip. */
  footSlipCm: number;
  /**
   * The same as far as it is from simulation 2's own slide of that foot over those steps (the
   * physics' slip on the ground under the friction the user set), or from none, whichever is
   * nearer, cm: the blend's kinematic skate. Without the result's simulations, the whole slide.
   */
  footSkateCm: number;
  /**
   * How far the output's horizontal centre of mass leaves simulation 2's over the transition, the
   * largest over its frames, cm (a slide the physics never made: NaN without the result's
   * simulations, respond(s, { simulations: true })).
   */
  departureCm: number;
  /**
   * How high the output hangs above the floor where simulation 2's body touches it (its lowest
   * point under 1 cm): the output's lowest point there, the largest over the transition's inner
   * frames, cm (a body held up by nothing; NaN without the result's simulations).
   */
  floatCm: number;
  /**
   * The most friction RULES.lowFriction could move the centre of mass beyond simulation 2's over the
   * transition, by Coulomb's law, cm: the ground's horizontal force (the centre of mass's
   * acceleration, from RULES.frictionBoundFrom on) beyond lowFriction times its normal force,
   * integrated twice. Where friction 0.2 can hold what this response asks of the ground, a floor of
   * friction 0.2 gives the same motion (NaN without the result's simulations).
   */
  frictionBoundCm: number;
  /** How far the attacker's root comes from where its own clip puts it, after the impact, horizontally, the largest over the frames, cm. */
  attackerShiftCm: number;
  /**
   * Largest slide of a planted attacker foot from the impact to the end, beyond its own clip's over
   * the same frames (the no-hit counterfactual's), cm: what stopping the attacker costs its feet.
   */
  attackerFootSkateCm: number;
  /**
   * Largest difference between the result's frames before the impact and the counterfactual's, in
   * any float but the root height: 0 when they agree (the push away then compares like with like).
   */
  beforeMismatch: { recipient: number; attacker: number };
  /**
   * Least and greatest root height of those frames above the counterfactual's, metres: the
   * pipeline may raise dipping mocap out of the ground (never lower it; see MAX_GROUND_LIFT).
   */
  beforeLift: { recipient: [number, number]; attacker: [number, number] };
}

/** Angle of the rotation between two quaternions (short arc), radians: 2 acos |a . b| of the normalised pair. */
function angleBetween(p: ArrayLike<number>, a: number, b: number): number {
  let d = 0, na = 0, nb = 0;
  for (let c = 0; c < 4; c++) {
    d += p[a + c]! * p[b + c]!;
    na += p[a + c]! ** 2;
    nb += p[b + c]! ** 2;
  }
  return 2 * Math.acos(Math.min(1, Math.abs(d) / Math.sqrt(na * nb)));
}

/** Fastest rotation and root over the frame steps k -> k + 1, k in [from, to), of poses at fps. */
export function stepSpeeds(poses: ArrayLike<number>, from: number, to: number, fps: number): { joint: number; which: string; root: number } {
  let joint = 0, root = 0, which = 'none';
  for (let k = from; k < to; k++) {
    const a = k * POSE_STRIDE, b = a + POSE_STRIDE;
    for (let q = 0; q <= JOINT_COUNT; q++) {
      const o = q === 0 ? POSE_ROOT_ROT : POSE_JOINT_ROT + 4 * (q - 1);
      const w = angleBetween(poses, a + o, b + o) * fps;
      if (w > joint) {
        joint = w;
        which = `${q === 0 ? 'root' : JOINT_NAMES[q - 1]} at frame ${k}`;
      }
    }
    root = Math.max(root, Math.hypot(poses[b]! - poses[a]!, poses[b + 1]! - poses[a + 1]!, poses[b + 2]! - poses[a + 2]!) * fps);
  }
  return { joint, which, root };
}

/** World position of body-frame point v of the body at offset t of a frame of body transforms. */
function worldPoint(bodies: ArrayLike<number>, t: number, vx: number, vy: number, vz: number, out: number[]): void {
  const qx = bodies[t + 3]!, qy = bodies[t + 4]!, qz = bodies[t + 5]!, qw = bodies[t + 6]!;
  // R(q) v written out (row by row of the rotation matrix).
  out[0] = bodies[t]! + (1 - 2 * (qy * qy + qz * qz)) * vx + 2 * (qx * qy - qw * qz) * vy + 2 * (qx * qz + qw * qy) * vz;
  out[1] = bodies[t + 1]! + 2 * (qx * qy + qw * qz) * vx + (1 - 2 * (qx * qx + qz * qz)) * vy + 2 * (qy * qz - qw * qx) * vz;
  out[2] = bodies[t + 2]! + 2 * (qx * qz - qw * qy) * vx + 2 * (qy * qz + qw * qx) * vy + (1 - 2 * (qx * qx + qy * qy)) * vz;
}

const _p = [0, 0, 0];

/** Lowest world y of body b's exact shape: a capsule's segment ends less its radius, a box's lowest corner. */
function lowestOf(def: CharacterDefinition, bodies: ArrayLike<number>, frameOffset: number, b: number): number {
  const s = def.bodies[b]!.shape, t = frameOffset + b * BODY_STRIDE, c = s.center;
  let low = Infinity;
  if (s.kind === 'capsule') {
    const ax = s.axis === 'x' ? 1 : 0, ay = s.axis === 'y' ? 1 : 0, az = s.axis === 'z' ? 1 : 0;
    for (const e of [-1, 1]) {
      worldPoint(bodies, t, c[0] + e * ax * s.halfLength, c[1] + e * ay * s.halfLength, c[2] + e * az * s.halfLength, _p);
      low = Math.min(low, _p[1]! - s.radius);
    }
  } else {
    const h = s.halfExtents;
    for (let i = 0; i < 8; i++) {
      worldPoint(bodies, t, c[0] + (i & 1 ? h[0] : -h[0]), c[1] + (i & 2 ? h[1] : -h[1]), c[2] + (i & 4 ? h[2] : -h[2]), _p);
      low = Math.min(low, _p[1]!);
    }
  }
  return low;
}

/** Lowest world y of frame k's bodies, metres. */
function frameLowest(def: CharacterDefinition, bodies: ArrayLike<number>, k: number): number {
  let low = Infinity;
  for (let b = 0; b < BODY_COUNT; b++) low = Math.min(low, lowestOf(def, bodies, k * BODY_FRAME_STRIDE, b));
  return low;
}

export function deepestBelowGround(def: CharacterDefinition, bodies: Float32Array, frames: number): number {
  let low = 0;
  for (let k = 0; k < frames; k++) low = Math.min(low, frameLowest(def, bodies, k));
  return -low;
}

/**
 * Largest slide of a planted foot's contact point over frames [from, to], metres, as quality.ts
 * defines it: over each step the sole's point lowest in its first frame; planted while low (below
 * PLANTED_HEIGHT, or PLANTED_LOW_HEIGHT and slow) and only from a slow step on; the step into
 * `from` may start an interval; each interval reads the farthest its summed slide gets.
 */
function cfAttackerBodies(def: CharacterDefinition, poses: Float32Array, n: number): Float32Array {
  const b = new Float32Array(n * BODY_FRAME_STRIDE);
  computeBodyTransforms(def, poses, n, b);
  return b;
}

/**
 * The step k - 1 -> k of a foot: its sole's lowest corner in frame k - 1, that corner's horizontal
 * slide over the step, and the lowest corner heights at both ends (world y).
 */
function footStep(bodies: Float32Array, foot: number, corners: readonly (readonly number[])[], k: number, a: number[], b: number[]) {
  const ta = (k - 1) * BODY_FRAME_STRIDE + foot * BODY_STRIDE, tb = ta + BODY_FRAME_STRIDE;
  let lowA = Infinity, lowB = Infinity, slideX = 0, slideZ = 0;
  for (const v of corners) {
    worldPoint(bodies, ta, v[0]!, v[1]!, v[2]!, a);
    worldPoint(bodies, tb, v[0]!, v[1]!, v[2]!, b);
    if (a[1]! < lowA) {
      lowA = a[1]!;
      slideX = b[0]! - a[0]!;
      slideZ = b[2]! - a[2]!;
    }
    lowB = Math.min(lowB, b[1]!);
  }
  return { lowA, lowB, slideX, slideZ };
}

/**
 * Largest slide of a planted foot over frames [from, to] of `bodies` at fps (see above). With a
 * reference (the bodies of simulation 2, its frame 0 at `reference.from`), a run's summed slide
 * counts only as far as it is from the reference foot's own summed slide over the same steps
 * (where that foot is down), or from none, whichever is nearer: a foot held still, or one that slips
 * as the physics slipped it, does not skate.
 */
export function plantedSlide(def: CharacterDefinition, bodies: Float32Array, from: number, to: number, fps: number, reference?: Sim2Bodies): number {
  let worst = 0;
  const a = [0, 0, 0], b = [0, 0, 0];
  for (const foot of SUPPORT_BODIES) {
    const s = def.bodies[foot]!.shape;
    if (s.kind !== 'box') throw new Error('quality-audit: expected box feet');
    const c = s.center, h = s.halfExtents;
    const corners = [0, 1, 2, 3, 4, 5, 6, 7].map((i) => [c[0] + (i & 1 ? h[0] : -h[0]), c[1] + (i & 2 ? h[1] : -h[1]), c[2] + (i & 4 ? h[2] : -h[2])] as const);
    let run: [number, number, number, number] | null = null;
    for (let k = Math.max(1, from); k <= to; k++) {
      const { lowA, lowB, slideX, slideZ } = footStep(bodies, foot, corners, k, a, b);
      const speed = Math.hypot(slideX, slideZ) * fps;
      const planted = (lowA < PLANTED_HEIGHT && lowB < PLANTED_HEIGHT) || (lowA < PLANTED_LOW_HEIGHT && lowB < PLANTED_LOW_HEIGHT && speed < PLANTED_SPEED);
      if (!planted) {
        run = null;
        continue;
      }
      if (run === null && speed >= PLANTED_SPEED) continue;
      run ??= [0, 0, 0, 0];
      if (k - 1 < from) continue;
      run[0] += slideX;
      run[1] += slideZ;
      const j = reference ? k - reference.from : -1;
      if (reference && j >= 1 && j < reference.frames) {
        const r = footStep(reference.bodies, foot, corners, j, a, b);
        if (r.lowA < PLANTED_LOW_HEIGHT && r.lowB < PLANTED_LOW_HEIGHT) {
          run[2] += r.slideX;
          run[3] += r.slideZ;
        }
      }
      // A foot held still, or one slipping as the physics slipped it, does not skate.
      worst = Math.max(worst, Math.min(Math.hypot(run[0], run[1]), Math.hypot(run[0] - run[2], run[1] - run[3])));
    }
  }
  return worst;
}

function clipNamed(library: MotionLibrary, name: string): Clip {
  const c = library.clips.find((x) => x.name === name);
  if (!c) throw new Error(`quality-audit: no clip "${name}" in the library`);
  return c;
}

/**
 * The no-hit counterfactual of a result: both clips as the scene places them (the resolved
 * scenario: starts, distance, facing, strength, hold, and a lateral offset if the scenario has
 * one), played or held for the result's frame count at its rate.
 */
export function counterfactual(def: CharacterDefinition, library: MotionLibrary, r: ResponseResult): { recipient: Float32Array; attacker: Float32Array } {
  const s = r.scenario as ResponseResult['scenario'] & { lateral?: number };
  // A variable, not a literal: the scene options may drop `strength` (it becomes a force) or gain `lateral`.
  const opts = {
    facing: (s.facingDeg * Math.PI) / 180,
    distance: s.distance,
    strength: s.strength,
    attackerStart: s.attackerStart,
    recipientStart: s.recipientStart,
    recipientHold: s.recipientHold,
    ...(s.lateral !== undefined ? { lateral: s.lateral } : {}),
  };
  const scene = placeScene(def, clipNamed(library, s.attackerClip), clipNamed(library, s.recipientClip), opts);
  return {
    recipient: trackPoses(scene.recipient, 0, r.fps, r.frameCount),
    attacker: trackPoses(scene.attacker, 0, r.fps, r.frameCount),
  };
}

/**
 * How far the root of a result frame before the impact may sit above the counterfactual's, metres:
 * lifting captured frames out of the ground (the shipped clips dip up to 8 cm) moves them up only.
 */
export const MAX_GROUND_LIFT = 0.1;

/** Largest difference over the first `frames` frames in every float but the root height (POSE_STRIDE layout). */
function maxAbsDiff(a: Float32Array, b: Float32Array, frames: number): number {
  let d = 0;
  for (let i = 0; i < frames * POSE_STRIDE; i++) if (i % POSE_STRIDE !== 1) d = Math.max(d, Math.abs(a[i]! - b[i]!));
  return d;
}

/** Least and greatest root height difference a - b over the first `frames` frames, metres ([0, 0] for none). */
function liftRange(a: Float32Array, b: Float32Array, frames: number): [number, number] {
  if (frames === 0) return [0, 0];
  let lo = Infinity, hi = -Infinity;
  for (let k = 0; k < frames; k++) {
    const d = a[k * POSE_STRIDE + 1]! - b[k * POSE_STRIDE + 1]!;
    lo = Math.min(lo, d);
    hi = Math.max(hi, d);
  }
  return [lo, hi];
}

/** Horizontal distance from (x, z) to the point at offset o of a frame-major array, metres. */
const hDist = (x: number, z: number, a: ArrayLike<number>, o: number) => Math.hypot(a[o]! - x, a[o + 2]! - z);

/** The largest horizontal distance between two tracks' roots over frames from..n-1, metres. */
function rootShift(a: Float32Array, b: Float32Array, from: number, n: number): number {
  let worst = 0;
  for (let k = Math.max(0, from); k < n; k++) worst = Math.max(worst, Math.hypot(a[k * POSE_STRIDE]! - b[k * POSE_STRIDE]!, a[k * POSE_STRIDE + 2]! - b[k * POSE_STRIDE + 2]!));
  return worst;
}

/** Simulation 2's body transforms, its frame 0 at the result's frame `from`. */
export interface Sim2Bodies {
  bodies: Float32Array;
  from: number;
  frames: number;
}

/** Simulation 2's body transforms, computed once for every figure that reads them (undefined without the result's simulations). */
export function sim2Bodies(def: CharacterDefinition, r: ResponseResult): Sim2Bodies | undefined {
  const sim2 = r.simulations?.sim2;
  if (!sim2) return undefined;
  const bodies = new Float32Array(sim2.frameCount * BODY_FRAME_STRIDE);
  computeBodyTransforms(def, sim2.poses, sim2.frameCount, bodies);
  return { bodies, from: sim2.fromFrame, frames: sim2.frameCount };
}

/** FrameAudit.frictionBoundCm of a result, metres (NaN without simulations). */
function frictionBound(def: CharacterDefinition, s2: Sim2Bodies | undefined, fps: number): number {
  if (!s2) return NaN;
  const K = s2.frames, dt = 1 / fps, g = 9.81;
  const bodies = s2.bodies;
  const c = Array.from({ length: K }, (_, k) => {
    const x = [0, 0, 0];
    centreOfMass(def, bodies, x, k * BODY_FRAME_STRIDE);
    return x;
  });
  let v = 0, d = 0;
  // Second differences over two-frame spans (the 60 fps frames are noisy at one).
  for (let k = 2; k < K - 2; k++) {
    if (k * dt < RULES.frictionBoundFrom) continue;
    const a = [0, 1, 2].map((i) => (c[k + 2]![i]! - 2 * c[k]![i]! + c[k - 2]![i]!) / (4 * dt * dt));
    const normal = a[1]! + g, horizontal = Math.hypot(a[0]!, a[2]!);
    v += Math.max(0, horizontal - RULES.lowFriction * Math.max(0, normal)) * dt;
    d += v * dt;
  }
  return d;
}

/** The largest horizontal distance between the output's centre of mass and simulation 2's over the transition frames t0..t1, metres (NaN without simulations). */
export function departure(def: CharacterDefinition, rb: Float32Array, s2: Sim2Bodies | undefined, t0: number, t1: number): number {
  if (!s2) return NaN;
  const a = [0, 0, 0], b = [0, 0, 0];
  let worst = 0;
  for (let k = t0; k <= t1 && k - s2.from < s2.frames; k++) {
    const j = k - s2.from;
    if (j < 0) continue;
    centreOfMass(def, s2.bodies, a, j * BODY_FRAME_STRIDE);
    centreOfMass(def, rb, b, k * BODY_FRAME_STRIDE);
    worst = Math.max(worst, Math.hypot(a[0]! - b[0]!, a[2]! - b[2]!));
  }
  return worst;
}

/** FrameAudit.floatCm of a result, metres (NaN without simulations). */
export function floating(def: CharacterDefinition, rb: Float32Array, s2: Sim2Bodies | undefined, n: number): number {
  if (!s2) return NaN;
  let worst = 0;
  for (let j = 1; j < s2.frames - 1 && s2.from + j < n; j++) {
    if (frameLowest(def, s2.bodies, j) > 0.01) continue;
    worst = Math.max(worst, frameLowest(def, rb, s2.from + j));
  }
  return worst;
}

/** Audits one result from its frames (and the no-hit counterfactual rebuilt from its resolved scenario). */
export function auditResponse(def: CharacterDefinition, library: MotionLibrary, r: ResponseResult): FrameAudit {
  const n = r.frameCount, fps = r.fps;
  const rp = r.recipient.poses, ap = r.attacker.poses;
  const rb = new Float32Array(n * BODY_FRAME_STRIDE), ab = new Float32Array(n * BODY_FRAME_STRIDE);
  computeBodyTransforms(def, rp, n, rb);
  computeBodyTransforms(def, ap, n, ab);
  const cf = counterfactual(def, library, r);

  const gR = deepestBelowGround(def, rb, n), gA = deepestBelowGround(def, ab, n);
  const proxies = capsuleProxies(def);
  const segR = new Float64Array(6 * BODY_COUNT), segA = new Float64Array(6 * BODY_COUNT);
  let pen = 0, penFrame = -1;
  for (let k = 0; k < n; k++) {
    worldSegments(proxies, rb, k * BODY_FRAME_STRIDE, segR);
    worldSegments(proxies, ab, k * BODY_FRAME_STRIDE, segA);
    const d = deepestOverlap(proxies, segR, segA).depth;
    if (d > pen) {
      pen = d; penFrame = k;
    }
  }
  const common = {
    scenario: r.scenario,
    contact: r.contact,
    fps,
    frameCount: n,
    groundPenetrationCm: Math.max(gR, gA) * 100,
    groundPenetrationWho: (gR === 0 && gA === 0 ? 'none' : gR >= gA ? 'recipient' : 'attacker') as FrameAudit['groundPenetrationWho'],
    characterPenetrationCm: pen * 100,
    characterPenetrationFrame: penFrame,
  };
  if (!r.contact || !r.transition) {
    return {
      ...common, t0: -1, t1: -1, transitionTime: 0, activeTime: 0, pushAwayRoot: NaN, pushAwayCom: NaN, pushSpeedCom: NaN,
      rootAtPush: [NaN, NaN], comAtPush: [NaN, NaN], bodyPlaces: new Float32Array(0), peakJointSpeed: 0, peakJoint: 'none', peakRootSpeed: 0,
      clipPeakJointSpeed: 0, clipPeakRootSpeed: 0, footSlipCm: 0, footSkateCm: 0, departureCm: NaN, floatCm: NaN, frictionBoundCm: NaN, attackerShiftCm: 0, attackerFootSkateCm: 0,
      beforeMismatch: { recipient: maxAbsDiff(rp, cf.recipient, n), attacker: maxAbsDiff(ap, cf.attacker, n) },
      beforeLift: { recipient: liftRange(rp, cf.recipient, n), attacker: liftRange(ap, cf.attacker, n) },
    };
  }
  const t0 = Math.round(r.transition.start * fps), t1 = Math.round(r.transition.end * fps);
  let nBefore = 0;
  while (nBefore < n && r.recipient.segment[nBefore] === SEGMENT.Before) nBefore++;

  // The attacker's root at the impact, as the result shows it.
  const ax = ap[t0 * POSE_STRIDE]!, az = ap[t0 * POSE_STRIDE + 2]!;
  const cfb = new Float32Array(n * BODY_FRAME_STRIDE);
  computeBodyTransforms(def, cf.recipient, n, cfb);
  const com = (bodies: Float32Array, k: number) => {
    const c = [0, 0, 0];
    centreOfMass(def, bodies, c, k * BODY_FRAME_STRIDE);
    return c;
  };
  const away = (dt: number) => {
    const k = Math.min(n - 1, t0 + Math.round(dt * fps));
    const cr = com(rb, k), cc = com(cfb, k);
    return {
      k,
      root: hDist(ax, az, rp, k * POSE_STRIDE) - hDist(ax, az, cf.recipient, k * POSE_STRIDE),
      com: hDist(ax, az, cr, 0) - hDist(ax, az, cc, 0),
      rootAt: [rp[k * POSE_STRIDE]!, rp[k * POSE_STRIDE + 2]!] as [number, number],
      comAt: [cr[0]!, cr[2]!] as [number, number],
    };
  };
  const s2 = sim2Bodies(def, r);
  const push = away(RULES.pushTime), early = away(RULES.pushSpeedTime);
  const speeds = stepSpeeds(rp, t0, Math.min(t1 + 1, n - 1), fps);
  const clip = clipNamed(library, r.match!.clip);
  const own = stepSpeeds(clip.poses, 0, clip.frameCount - 1, clip.fps);
  const transitionTime = (t1 - t0) / fps;
  return {
    ...common,
    t0,
    t1,
    transitionTime,
    activeTime: transitionTime - r.scenario.delay,
    pushAwayRoot: push.root,
    pushAwayCom: push.com,
    pushSpeedCom: early.com / ((early.k - t0) / fps || 1),
    rootAtPush: push.rootAt,
    comAtPush: push.comAt,
    bodyPlaces: placesOf(rb, t0, Math.min(n - 1, push.k)),
    peakJointSpeed: speeds.joint,
    peakJoint: speeds.which,
    peakRootSpeed: speeds.root,
    clipPeakJointSpeed: own.joint,
    clipPeakRootSpeed: own.root,
    footSlipCm: plantedSlide(def, rb, t0, t1, fps) * 100,
    footSkateCm: plantedSlide(def, rb, t0, t1, fps, s2) * 100,
    departureCm: departure(def, rb, s2, t0, t1) * 100,
    floatCm: floating(def, rb, s2, n) * 100,
    frictionBoundCm: frictionBound(def, s2, fps) * 100,
    attackerShiftCm: rootShift(ap, cf.attacker, t0, n) * 100,
    attackerFootSkateCm: Math.max(0, plantedSlide(def, ab, t0, n - 1, fps) - plantedSlide(def, cfAttackerBodies(def, cf.attacker, n), t0, n - 1, fps)) * 100,
    beforeMismatch: { recipient: maxAbsDiff(rp, cf.recipient, nBefore), attacker: maxAbsDiff(ap, cf.attacker, t0) },
    beforeLift: { recipient: liftRange(rp, cf.recipient, nBefore), attacker: liftRange(ap, cf.attacker, t0) },
  };
}

/**
 * Throws unless the result's frames before the impact are the counterfactual's (so the push away
 * compares like with like): equal but for the root height, which may be raised by up to MAX_GROUND_LIFT.
 */
export function assertBeforeMatches(a: FrameAudit, tolerance = 1e-4): void {
  const m = a.beforeMismatch, l = a.beforeLift;
  const lifted = (r: [number, number]) => r[0] >= -tolerance && r[1] <= MAX_GROUND_LIFT + tolerance;
  if (!(m.recipient <= tolerance && m.attacker <= tolerance && lifted(l.recipient) && lifted(l.attacker))) {
    throw new Error(
      `quality-audit: ${describeScenario(a.scenario)}: the frames before the impact differ from the no-hit counterfactual by ` +
        `${m.recipient} (recipient) and ${m.attacker} (attacker) in rotations and horizontal root, and their root heights by ` +
        `${l.recipient.map((v) => v.toFixed(4)).join('..')} m (recipient) and ${l.attacker.map((v) => v.toFixed(4)).join('..')} m (attacker)`,
    );
  }
}

export function describeScenario(s: Required<Scenario>): string {
  return `${s.attackerClip.replace('humanoid3d_', '')} at ${s.facingDeg} deg on ${s.recipientClip.replace('humanoid3d_', '')}${s.recipientHold ? ' held' : ''}, strength ${s.strength}, delay ${s.delay}, friction ${s.friction}`;
}

/** Why one audited response fails each per-response rule: a message, or null when it passes. */
export function ruleFailures(a: FrameAudit): Record<'pushAway' | 'jointSpeed' | 'rootSpeed' | 'groundPenetration' | 'characterPenetration', string | null> {
  const cm = (v: number) => `${v.toFixed(1)} cm`;
  return {
    pushAway: !a.contact ? 'no contact'
      : a.pushAwayRoot > 0 && a.pushAwayCom > 0 ? null
      : `root ${cm(a.pushAwayRoot * 100)}, centre of mass ${cm(a.pushAwayCom * 100)} farther than without the hit`,
    jointSpeed: a.peakJointSpeed <= Math.max(RULES.maxJointSpeed, a.clipPeakJointSpeed) ? null
      : `${a.peakJointSpeed.toFixed(0)} rad/s (${a.peakJoint}; the clip's own peak ${a.clipPeakJointSpeed.toFixed(0)})`,
    rootSpeed: a.peakRootSpeed <= Math.max(RULES.maxRootSpeed, a.clipPeakRootSpeed) ? null
      : `${a.peakRootSpeed.toFixed(2)} m/s (the clip's own peak ${a.clipPeakRootSpeed.toFixed(2)})`,
    groundPenetration: a.groundPenetrationCm <= RULES.maxGroundPenetrationCm ? null : `${cm(a.groundPenetrationCm)} (${a.groundPenetrationWho})`,
    characterPenetration: a.characterPenetrationCm <= RULES.maxCharacterPenetrationCm ? null
      : `${cm(a.characterPenetrationCm)} at frame ${a.characterPenetrationFrame} (transition ${a.t0}-${a.t1})`,
  };
}

/** Stronger pushes farther: null if strength `hard` beats `soft` in the centre of mass's speed away and its push away, else why not. */
export function strengthFailure(soft: FrameAudit, hard: FrameAudit): string | null {
  if (!soft.contact || !hard.contact) return `no contact (strength ${soft.contact ? hard.scenario.strength : soft.scenario.strength})`;
  if (hard.pushSpeedCom > soft.pushSpeedCom && hard.pushAwayCom > soft.pushAwayCom) return null;
  return `speed away ${soft.pushSpeedCom.toFixed(2)} -> ${hard.pushSpeedCom.toFixed(2)} m/s, push away ${(soft.pushAwayCom * 100).toFixed(1)} -> ${(hard.pushAwayCom * 100).toFixed(1)} cm`;
}

/**
 * How different two variants of one scenario look (a delay or friction pair): the distance between
 * their centres of mass at pushTime after the impact, and the difference of their foot slides, cm.
 */
export function variantDifferenceCm(a: FrameAudit, b: FrameAudit): { displacement: number; footSlip: number; body: number } {
  let body = 0;
  const n = Math.min(a.bodyPlaces.length, b.bodyPlaces.length);
  for (let i = 0; i < n; i += 3) body = Math.max(body, Math.hypot(a.bodyPlaces[i]! - b.bodyPlaces[i]!, a.bodyPlaces[i + 1]! - b.bodyPlaces[i + 1]!, a.bodyPlaces[i + 2]! - b.bodyPlaces[i + 2]!));
  return {
    displacement: Math.hypot(a.comAtPush[0] - b.comAtPush[0], a.comAtPush[1] - b.comAtPush[1]) * 100,
    footSlip: Math.abs(a.footSlipCm - b.footSlipCm),
    body: body * 100,
  };
}

/**
 * Whether two variants of a scenario (a delay or friction pair) look alike: their centre of mass
 * RULES.pushTime after the impact, their foot slip, and every body's place over that time all
 * within RULES.minVariantDifferenceCm of each other. The bodies' places count because the delay
 * changes the posture more than where the body goes: of the 8 delay pairs whose centre of mass and
 * foot slip differed by under 5 cm, 7 had a body 10-87 cm apart within the half second; a
 * near-identical pair (delay 0.3 against 0.31 s, friction 1.0 against 1.02) differs by 0.6 and
 * 0.0 cm median, over 5 cm in 3 and 1 of 48.
 */
export function variantsAlike(d: { displacement: number; footSlip: number; body: number }): boolean {
  const m = RULES.minVariantDifferenceCm;
  return !(d.displacement > m || d.footSlip > m || d.body > m);
}

/** Every body's world position over frames from .. to of body transforms, 3 floats a body. */
function placesOf(bodies: Float32Array, from: number, to: number): Float32Array {
  const out = new Float32Array(Math.max(0, to - from + 1) * BODY_COUNT * 3);
  for (let k = from, i = 0; k <= to; k++) {
    for (let b = 0; b < BODY_COUNT; b++, i += 3) {
      const o = k * BODY_FRAME_STRIDE + b * BODY_STRIDE;
      out[i] = bodies[o]!;
      out[i + 1] = bodies[o + 1]!;
      out[i + 2] = bodies[o + 2]!;
    }
  }
  return out;
}

/** Computes and audits every scenario in turn (check each with assertBeforeMatches or beforeMatches before trusting its push away). */
export async function auditGrid(ctx: ResponseContext, scenarios: Scenario[]): Promise<FrameAudit[]> {
  const out: FrameAudit[] = [];
  for (const s of scenarios) out.push(auditResponse(ctx.character, ctx.library, await computeResponse(ctx, s, undefined, { simulations: true })));
  return out;
}

/** Whether assertBeforeMatches passes. */
export function beforeMatches(a: FrameAudit): boolean {
  try {
    assertBeforeMatches(a);
    return true;
  } catch {
    return false;
  }
}

/** The fixed grid's strikes and facings. */
export const GRID_STRIKES = ['humanoid3d_kick', 'humanoid3d_punch', 'humanoid3d_spinkick'] as const;
export const GRID_FACINGS: readonly number[] = [0, 45, 90, 135, 180, 225, 270, 315];

/** Every strike at every facing on humanoid3d_walk (held: standing, or playing: walking), with extra fields. */
export function strikeGrid(extra: Partial<Scenario> & { recipientHold: boolean }): Scenario[] {
  const out: Scenario[] = [];
  for (const attackerClip of GRID_STRIKES) {
    for (const facingDeg of GRID_FACINGS) out.push({ attackerClip, recipientClip: 'humanoid3d_walk', facingDeg, ...extra });
  }
  return out;
}

export function median(xs: number[]): number {
  const s = xs.filter((v) => !Number.isNaN(v)).sort((a, b) => a - b);
  if (s.length === 0) return NaN;
  const m = s.length >> 1;
  return s.length % 2 ? s[m]! : (s[m - 1]! + s[m]!) / 2;
}
