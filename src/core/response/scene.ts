/**
 * The kinematic scene before the impact (paper section 5): both characters play their clips, placed
 * so that the recipient stands where the strike lands with the requested facing, and contact is
 * checked at 30 frames per second. Times are scene seconds from the scenario's start.
 */
import { BODY_COUNT, BODY_FRAME_STRIDE, BODY_STRIDE, POSE_ROOT_ROT, POSE_STRIDE, VEL_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import type { Clip } from '../motion/clip.ts';
import { computeBodyTransforms } from '../motion/fk.ts';
import { clipDuration, samplePose, samplePoseVelocity } from '../motion/sample.ts';
import { headingOf, placementFor, placePose, placeVelocity, type Placement } from './placement.ts';
import { capsuleProxies, deepestOverlap, worldSegments, type Proxies } from './proxies.ts';

/** Rate of the kinematic contact check, Hz (the paper's 30 fps). */
export const CONTACT_CHECK_RATE = 30;
/** How deep the striking body reaches into the recipient's trunk or head at the default distance, metres. */
export const DEFAULT_STRIKE_DEPTH = 0.06;
/** Bodies that can deliver a strike: the hands and the feet. */
export const STRIKING_BODIES: readonly number[] = [6, 9, 12, 15];
/** Where a strike is aimed: the recipient's trunk (pelvis, abdomen, chest) and head (a mask over bodies). */
export const TARGET_MASK = 0b1111;
/** Range of the default root-to-root distance, metres. */
export const MIN_DISTANCE = 0.3;
export const MAX_DISTANCE = 2.5;

/** A clip played from `start` at `speed` times its captured rate, placed in the world. */
export interface Track {
  clip: Clip;
  start: number;
  speed: number;
  placement: Placement;
}

/** Scene duration the track covers before its clip ends, seconds. */
export function trackDuration(tr: Track): number {
  return tr.speed === 0 ? Infinity : Math.max(0, clipDuration(tr.clip) - tr.start) / tr.speed;
}

/** The track's pose at scene time t (POSE_STRIDE floats at out[oo]). */
export function trackPose(tr: Track, t: number, out: Float32Array | Float64Array, oo = 0): void {
  samplePose(tr.clip, tr.start + tr.speed * t, out, oo);
  placePose(tr.placement, out, oo);
}

/** The track's pose velocity at scene time t (VEL_STRIDE floats at out[oo]), scaled by its speed. */
export function trackVelocity(tr: Track, t: number, out: Float32Array | Float64Array, oo = 0): void {
  samplePoseVelocity(tr.clip, tr.start + tr.speed * t, out, oo);
  for (let k = 0; k < VEL_STRIDE; k++) out[oo + k]! *= tr.speed;
  placeVelocity(tr.placement, out, oo);
}

/** Poses of a track at `rate` Hz for `frames` frames from scene time t0 (frame-major). */
export function trackPoses(tr: Track, t0: number, rate: number, frames: number, out = new Float32Array(frames * POSE_STRIDE)): Float32Array {
  for (let k = 0; k < frames; k++) trackPose(tr, t0 + k / rate, out, k * POSE_STRIDE);
  return out;
}

const _pose = new Float64Array(POSE_STRIDE);
const _bodiesA = new Float64Array(BODY_FRAME_STRIDE);
const _bodiesB = new Float64Array(BODY_FRAME_STRIDE);
const _segA = new Float64Array(6 * BODY_COUNT);
const _segB = new Float64Array(6 * BODY_COUNT);

function trackBodies(def: CharacterDefinition, tr: Track, t: number, out: Float64Array): void {
  trackPose(tr, t, _pose);
  computeBodyTransforms(def, _pose, 1, out);
}

/** The strike: which body delivers it, when and how fast. */
export interface Strike {
  body: number;
  /**
   * Time in the attacker clip where the strike lands, seconds: the striking body's greatest
   * horizontal reach from the attacker's root within STRIKE_WINDOW of its peak speed.
   */
  clipTime: number;
  /** Peak speed of the striking body's frame origin, m/s (at playback speed 1). */
  peakSpeed: number;
}

/** Half-width of the window around the peak speed in which the strike's full reach is sought, seconds. */
export const STRIKE_WINDOW = 0.25;

/** Finds the strike of an attacker clip from `start`: the hand or foot with the highest peak speed. */
export function findStrike(clip: Clip, start: number): Strike {
  const bodies = clip.bodies;
  let body = STRIKING_BODIES[0]!, peak = 0, peakFrame = 0;
  const f0 = Math.max(1, Math.ceil(start * clip.fps));
  for (let f = f0; f < clip.frameCount; f++) {
    for (const b of STRIKING_BODIES) {
      const p = (f - 1) * BODY_FRAME_STRIDE + b * BODY_STRIDE, q = f * BODY_FRAME_STRIDE + b * BODY_STRIDE;
      const v = Math.hypot(bodies[q]! - bodies[p]!, bodies[q + 1]! - bodies[p + 1]!, bodies[q + 2]! - bodies[p + 2]!) * clip.fps;
      if (v > peak) {
        peak = v; body = b; peakFrame = f;
      }
    }
  }
  const w = Math.round(STRIKE_WINDOW * clip.fps);
  let reach = -1, reachFrame = peakFrame;
  for (let f = Math.max(f0 - 1, peakFrame - w); f <= Math.min(clip.frameCount - 1, peakFrame + w); f++) {
    const o = f * BODY_FRAME_STRIDE, q = o + body * BODY_STRIDE;
    const r = Math.hypot(bodies[q]! - bodies[o]!, bodies[q + 2]! - bodies[o + 2]!);
    if (r > reach) {
      reach = r; reachFrame = f;
    }
  }
  return { body, clipTime: reachFrame / clip.fps, peakSpeed: peak };
}

/** A scenario placed in the world: both tracks, the strike and its scene time. */
export interface PlacedScene {
  attacker: Track;
  recipient: Track;
  strike: Strike;
  /** Scene time of the strike's peak, seconds. */
  strikeTime: number;
  /** Horizontal root-to-root distance at the strike time, metres. */
  distance: number;
  /** Unit horizontal direction of the strike (x, z): from the attacker's root toward the striking body. */
  direction: [number, number];
}

/**
 * Places the scene. The attacker starts at the origin facing +Z. At the strike's peak the
 * recipient's root is `distance` metres from the attacker's along the strike direction, with its
 * heading turned by facing (radians: 0 faces the attacker, pi/2 shows its left side). Without a
 * distance, the one at which the striking body reaches DEFAULT_STRIKE_DEPTH into the trunk.
 */
export function placeScene(
  def: CharacterDefinition,
  attackerClip: Clip,
  recipientClip: Clip,
  opts: { facing: number; distance?: number; strength: number; attackerStart: number; recipientStart: number; recipientHold?: boolean },
): PlacedScene {
  samplePose(attackerClip, opts.attackerStart, _pose);
  const a0: Placement = placementFor(_pose[0]!, _pose[2]!, headingOf(_pose, POSE_ROOT_ROT), 0, 0, 0);
  const attacker: Track = { clip: attackerClip, start: opts.attackerStart, speed: opts.strength, placement: a0 };
  const strike = findStrike(attackerClip, opts.attackerStart);
  const strikeTime = Math.max(0, (strike.clipTime - opts.attackerStart) / opts.strength);

  trackBodies(def, attacker, strikeTime, _bodiesA);
  const ax = _bodiesA[0]!, az = _bodiesA[2]!;
  let dx = _bodiesA[strike.body * BODY_STRIDE]! - ax, dz = _bodiesA[strike.body * BODY_STRIDE + 2]! - az;
  let n = Math.hypot(dx, dz);
  if (n < 0.05) {
    // A strike straight up or down: use the attacker's heading.
    const h = headingOf(_bodiesA, 3);
    dx = Math.sin(h);
    dz = Math.cos(h);
    n = 1;
  }
  dx /= n;
  dz /= n;
  const towardAttacker = Math.atan2(-dx, -dz);
  const recipientHeading = towardAttacker - opts.facing;
  const recipientAt = (dist: number): Track => {
    const speed = opts.recipientHold ? 0 : 1;
    samplePose(recipientClip, opts.recipientStart + speed * strikeTime, _pose);
    const pl = placementFor(_pose[0]!, _pose[2]!, headingOf(_pose, POSE_ROOT_ROT), ax + dx * dist, az + dz * dist, recipientHeading);
    return { clip: recipientClip, start: opts.recipientStart, speed, placement: pl };
  };

  let distance = opts.distance;
  if (distance === undefined) {
    const proxies = capsuleProxies(def);
    worldSegments(proxies, _bodiesA, 0, _segA);
    const depthAt = (dist: number): number => {
      trackBodies(def, recipientAt(dist), strikeTime, _bodiesB);
      worldSegments(proxies, _bodiesB, 0, _segB);
      return strikeDepth(proxies, strike.body, _segA, _segB);
    };
    // The largest distance at which the strike reaches DEFAULT_STRIKE_DEPTH into the target
    // (the depth is not monotonic near the attacker, so scan inward from far away).
    distance = MIN_DISTANCE;
    for (let d = MAX_DISTANCE; d >= MIN_DISTANCE; d -= 0.01) {
      if (depthAt(d) >= DEFAULT_STRIKE_DEPTH) {
        distance = d;
        break;
      }
    }
  }
  return { attacker, recipient: recipientAt(distance), strike, strikeTime, distance, direction: [dx, dz] };
}

function strikeDepth(proxies: Proxies, body: number, segA: Float64Array, segB: Float64Array): number {
  // Only the striking body against the trunk.
  const one = new Float64Array(6 * BODY_COUNT).fill(1e9);
  one.set(segA.subarray(6 * body, 6 * body + 6), 6 * body);
  return deepestOverlap(proxies, one, segB, TARGET_MASK).depth;
}

/** The first contact of the kinematic playback, checked at CONTACT_CHECK_RATE. */
export interface KinematicContact {
  /** Scene time of the first check that found contact, seconds. */
  time: number;
  /** Scene time where the simulation starts: the check before it (the last frame without contact). */
  startTime: number;
  attackerBody: number;
  recipientBody: number;
  depth: number;
}

/** Checks contact at 30 fps until either clip ends (or `until`); null when nothing touches. */
export function firstContact(def: CharacterDefinition, scene: PlacedScene, until = Infinity): KinematicContact | null {
  const proxies = capsuleProxies(def);
  const end = Math.min(until, trackDuration(scene.attacker));
  for (let k = 0; k / CONTACT_CHECK_RATE <= end; k++) {
    const t = k / CONTACT_CHECK_RATE;
    trackBodies(def, scene.attacker, t, _bodiesA);
    trackBodies(def, scene.recipient, t, _bodiesB);
    worldSegments(proxies, _bodiesA, 0, _segA);
    worldSegments(proxies, _bodiesB, 0, _segB);
    const o = deepestOverlap(proxies, _segA, _segB);
    if (o.depth > 0) {
      return { time: t, startTime: Math.max(0, (k - 1) / CONTACT_CHECK_RATE), attackerBody: o.a, recipientBody: o.b, depth: o.depth };
    }
  }
  return null;
}

/**
 * Places the scene as placeScene does, and if the two characters already overlap at its first
 * frame (a walking recipient placed for the strike can start inside the attacker), starts the
 * scene later, both clips together, one contact-check period at a time, until they start apart or
 * the strike is one period away. Returns the scene with the start times it used.
 */
export function placeSceneApart(
  def: CharacterDefinition,
  attackerClip: Clip,
  recipientClip: Clip,
  opts: { facing: number; distance?: number; strength: number; attackerStart: number; recipientStart: number; recipientHold?: boolean },
): { scene: PlacedScene; contact: KinematicContact | null; attackerStart: number; recipientStart: number } {
  let { attackerStart, recipientStart } = opts;
  const dt = 1 / CONTACT_CHECK_RATE;
  for (;;) {
    const scene = placeScene(def, attackerClip, recipientClip, { ...opts, attackerStart, recipientStart });
    const contact = firstContact(def, scene);
    if (contact === null || contact.time > 0 || scene.strikeTime <= dt) return { scene, contact, attackerStart, recipientStart };
    attackerStart += dt * opts.strength;
    if (!opts.recipientHold) recipientStart += dt;
  }
}
