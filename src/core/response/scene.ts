/**
 * The kinematic scene before the impact (paper section 5): both characters play their clips, placed
 * so that the strike (strike.ts) lands on the recipient's trunk or head with the requested facing,
 * and the first contact is found by the swept check of contact.ts. Times are scene seconds from the
 * scenario's start. Both clips play as captured: a scenario's strength is a force (passes.ts), not
 * a playback speed.
 */
import { BODY_COUNT, BODY_FRAME_STRIDE, BODY_NAMES, BODY_STRIDE, POSE_ROOT_ROT, POSE_STRIDE, VEL_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import type { Clip } from '../motion/clip.ts';
import { computeBodyTransforms } from '../motion/fk.ts';
import { clipDuration, samplePose, samplePoseVelocity } from '../motion/sample.ts';
import { CONTACT_CHECK_RATE, sweptFirstContact, type ContactSource, type SweptContact } from './contact.ts';
import { RECORD_RATE } from './passes.ts';
import { headingOf, placementFor, placePose, placeVelocity, type Placement } from './placement.ts';
import { capsuleProxies, segmentDistanceSq, worldSegments, type Proxies } from './proxies.ts';
import { DEFAULT_STRIKE_DEPTH, DEPTH_WINDOW, findStrike, strikeDistance, strikingLimb, TARGET_MASK, type Strike } from './strike.ts';
import { datan2, dcos, dsin } from '../motion/dmath.ts';

/** Range of the default root-to-root distance, metres. */
export const MIN_DISTANCE = 0.3;
export const MAX_DISTANCE = 2.5;
/**
 * Placements tried in this order when another body touches before the strike (a spin kick's
 * wind-up arm): the strike a little shallower (depths, metres), then off the target's centre line
 * (sideways offsets across the strike direction, metres).
 */
export const LATERAL_OFFSETS: readonly number[] = [0, 0.05, -0.05, 0.1, -0.1, 0.15, -0.15];
/** A contact other than the strike no deeper than this may be left to the mocap (and reported), metres. */
export const GRAZE_DEPTH = 0.02;
export const FALLBACK_DEPTHS: readonly number[] = [DEFAULT_STRIKE_DEPTH, 0.045, 0.03, 0.02];

/** A clip played from `start` at `speed` times its captured rate (1, or 0 to hold), placed in the world. */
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
const _bodiesS = new Float64Array(BODY_FRAME_STRIDE);

function trackBodies(def: CharacterDefinition, tr: Track, t: number, out: Float64Array): void {
  trackPose(tr, t, _pose);
  computeBodyTransforms(def, _pose, 1, out);
}

/** The world segments of a track's proxies at time t (proxies.ts worldSegments), into out. */
function trackSegments(def: CharacterDefinition, proxies: Proxies, tr: Track, t: number, out: Float64Array): void {
  trackBodies(def, tr, t, _bodiesS);
  worldSegments(proxies, _bodiesS, 0, out);
}

/** trackSegments through a memo of this track's segments by time: each time's are computed once. */
function memoSegments(def: CharacterDefinition, proxies: Proxies, tr: Track, t: number, out: Float64Array, memo: Map<number, Float64Array> | undefined): void {
  if (!memo) return trackSegments(def, proxies, tr, t, out);
  let seg = memo.get(t);
  if (!seg) {
    seg = new Float64Array(6 * BODY_COUNT);
    trackSegments(def, proxies, tr, t, seg);
    memo.set(t, seg);
  }
  out.set(seg);
}

/** A scenario placed in the world: both tracks, the strike and its scene time. */
export interface PlacedScene {
  attacker: Track;
  recipient: Track;
  strike: Strike;
  /** Scene time of the strike's full reach, seconds. */
  strikeTime: number;
  /** Horizontal root-to-root distance along the strike direction at the strike time, metres. */
  distance: number;
  /** Sideways offset of the recipient across the strike direction, metres (+: to the strike's left). */
  lateral: number;
  /** How deep the striking body reaches into the target's proxies around the strike time, metres. */
  strikeDepth: number;
  /** Unit horizontal direction of the strike (x, z): from the attacker's root toward the striking body. */
  direction: [number, number];
}

export interface SceneOptions {
  facing: number;
  distance?: number;
  lateral?: number;
  /** How deep the strike should reach into the target, metres (default DEFAULT_STRIKE_DEPTH). */
  depth?: number;
  attackerStart: number;
  recipientStart: number;
  recipientHold?: boolean;
}

/**
 * Places the scene. The attacker starts at the origin facing +Z. At the strike's moment the
 * recipient's root is `distance` metres from the attacker's along the strike direction (and
 * `lateral` across it), with its heading turned by facing (radians: 0 faces the attacker, pi/2
 * shows its left side). Without a distance, the largest at which the striking body reaches
 * DEFAULT_STRIKE_DEPTH into the trunk or head within DEPTH_WINDOW of the strike's moment; where
 * no distance reaches that deep (a punch at neck height), the one at 80% of the deepest reach.
 * `attackerMemo` keeps the attacker's proxies' world segments by scene time across calls with the same
 * attacker clip and start (placeSceneApart's placements), so each is computed once.
 */
export function placeScene(
  def: CharacterDefinition, attackerClip: Clip, recipientClip: Clip, opts: SceneOptions, attackerMemo?: Map<number, Float64Array>,
): PlacedScene {
  samplePose(attackerClip, opts.attackerStart, _pose);
  const a0: Placement = placementFor(_pose[0]!, _pose[2]!, headingOf(_pose, POSE_ROOT_ROT), 0, 0, 0);
  const attacker: Track = { clip: attackerClip, start: opts.attackerStart, speed: 1, placement: a0 };
  const strike = findStrike(attackerClip, opts.attackerStart);
  const strikeTime = Math.max(0, strike.clipTime - opts.attackerStart);
  const lateral = opts.lateral ?? 0;

  trackBodies(def, attacker, strikeTime, _bodiesA);
  const ax = _bodiesA[0]!, az = _bodiesA[2]!;
  let dx = _bodiesA[strike.body * BODY_STRIDE]! - ax, dz = _bodiesA[strike.body * BODY_STRIDE + 2]! - az;
  let n = Math.hypot(dx, dz);
  if (n < 0.05) {
    // A strike straight up or down: use the attacker's heading.
    const h = headingOf(_bodiesA, 3);
    dx = dsin(h);
    dz = dcos(h);
    n = 1;
  }
  dx /= n;
  dz /= n;
  const towardAttacker = datan2(-dx, -dz);
  const recipientHeading = towardAttacker - opts.facing;
  // Across the strike direction on the ground (Y up, right-handed: (dz, -dx) is to its left).
  const lx = dz, lz = -dx;
  const recipientAt = (dist: number): Track => {
    const speed = opts.recipientHold ? 0 : 1;
    samplePose(recipientClip, opts.recipientStart + speed * strikeTime, _pose);
    const pl = placementFor(_pose[0]!, _pose[2]!, headingOf(_pose, POSE_ROOT_ROT), ax + dx * dist + lx * lateral, az + dz * dist + lz * lateral, recipientHeading);
    return { clip: recipientClip, start: opts.recipientStart, speed, placement: pl };
  };

  let distance = opts.distance;
  let depth = NaN;
  const proxies = capsuleProxies(def);
  // Both characters' proxies around the strike's moment, the recipient at distance 0.
  const near = recipientAt(0);
  const strikeSeg: Float64Array[] = [], targetSeg: Float64Array[] = [];
  const samples = Math.round(2 * DEPTH_WINDOW * 120);
  // A held recipient stands the same at every sample.
  if (near.speed === 0) trackBodies(def, near, 0, _bodiesB);
  for (let i = 0; i <= samples; i++) {
    const t = Math.max(0, strikeTime - DEPTH_WINDOW + i / 120);
    const sa = new Float64Array(6 * BODY_COUNT), sb = new Float64Array(6 * BODY_COUNT);
    memoSegments(def, proxies, attacker, t, sa, attackerMemo);
    if (near.speed !== 0) trackBodies(def, near, t, _bodiesB);
    worldSegments(proxies, _bodiesB, 0, sb);
    strikeSeg.push(sa);
    targetSeg.push(sb);
  }
  if (distance === undefined) {
    const goal = opts.depth ?? DEFAULT_STRIKE_DEPTH;
    let r = strikeDistance(proxies, strike.body, strikeSeg, targetSeg, dx, dz, goal, MIN_DISTANCE, MAX_DISTANCE);
    if (r.depth < goal && r.depth > 0.005) {
      r = strikeDistance(proxies, strike.body, strikeSeg, targetSeg, dx, dz, 0.8 * r.depth, MIN_DISTANCE, MAX_DISTANCE);
    }
    distance = r.distance;
    depth = r.depth;
  } else {
    const r = strikeDistance(proxies, strike.body, strikeSeg, targetSeg, dx, dz, Infinity, distance, distance);
    depth = r.depth;
  }
  return { attacker, recipient: recipientAt(distance), strike, strikeTime, distance, lateral, strikeDepth: depth, direction: [dx, dz] };
}

/** The first contact of the kinematic playback (swept, contact.ts). */
export interface KinematicContact {
  /** Scene time of the first sample that found contact, seconds. */
  time: number;
  /**
   * Scene time where the simulation starts: the last display frame (RECORD_RATE) at or before the
   * last contact-free sample, so the rewind starts from a mocap frame before the real first contact.
   */
  startTime: number;
  attackerBody: number;
  recipientBody: number;
  depth: number;
}

/**
 * A track as the contact check's source, by its proxies' world segments. A held track's are
 * computed once; with a `memo` (times to segments, for this track only), each time's are computed
 * once, and a later check of the same track (another placement of the recipient) reads them back.
 */
function sourceOf(def: CharacterDefinition, tr: Track, memo?: Map<number, Float64Array>): ContactSource {
  const proxies = capsuleProxies(def);
  if (tr.speed === 0) {
    const held = new Float64Array(6 * BODY_COUNT);
    trackSegments(def, proxies, tr, 0, held);
    return { segments: (_t, out) => out.set(held) };
  }
  return { segments: (t, out) => memoSegments(def, proxies, tr, t, out, memo) };
}

/**
 * Checks contact (swept) until either clip ends (or `until`); null when nothing touches. With a
 * `graze` depth (metres), a contact that is not the strike (isStrikeContact) and no deeper than it
 * is passed over, as the mocap plays through it (a spin kick's wind-up arm brushing the
 * recipient's hand), and the deepest such graze is written to `grazed`.
 */
export function firstContact(
  def: CharacterDefinition, scene: PlacedScene, until = Infinity, graze = 0, grazed?: { depth: number; contact: KinematicContact | null },
  attackerMemo?: Map<number, Float64Array>,
): KinematicContact | null {
  const end = Math.min(until, trackDuration(scene.attacker));
  const kin = (c: SweptContact): KinematicContact => ({
    time: c.time, startTime: Math.max(0, Math.floor(c.freeTime * RECORD_RATE + 1e-6) / RECORD_RATE),
    attackerBody: c.attackerBody, recipientBody: c.recipientBody, depth: c.depth,
  });
  const c = sweptFirstContact(def, sourceOf(def, scene.attacker, attackerMemo), sourceOf(def, scene.recipient), 0, end, (h) => {
    if (graze <= 0 || h.depth > graze || isStrikeContact(scene, kin(h))) return true;
    if (grazed && h.depth > grazed.depth) {
      grazed.depth = h.depth;
      grazed.contact = kin(h);
    }
    return false;
  });
  return c ? kin(c) : null;
}

/** A contact of the striking limb this close to the strike's moment is the strike (on an arm that covers the trunk, say), seconds. */
export const STRIKE_CONTACT_WINDOW = 0.15;

/**
 * Whether a contact is the strike itself: the striking body on the trunk or head, or any body of
 * the striking limb on the recipient within STRIKE_CONTACT_WINDOW of the strike's moment.
 */
export function isStrikeContact(scene: PlacedScene, c: KinematicContact): boolean {
  if (c.attackerBody === scene.strike.body && ((TARGET_MASK >> c.recipientBody) & 1) === 1) return true;
  return strikingLimb(scene.strike.body).includes(c.attackerBody) && Math.abs(c.time - scene.strikeTime) <= STRIKE_CONTACT_WINDOW;
}

/**
 * Places the scene as placeScene does, and if the two characters already overlap at its first
 * frame (a walking recipient placed for the strike can start inside the attacker), starts the
 * scene later, both clips together, one contact-check period at a time, until they start apart or
 * the strike is one period away. Without a given distance, when another body touches first (a
 * spin kick's wind-up arm), tries the sideways offsets of LATERAL_OFFSETS for a placement where the
 * strike is the first contact; if none is, keeps the centred one and says so in `warnings`.
 */
export function placeSceneApart(
  def: CharacterDefinition,
  attackerClip: Clip,
  recipientClip: Clip,
  opts: SceneOptions,
): { scene: PlacedScene; contact: KinematicContact | null; attackerStart: number; recipientStart: number; warnings: string[] } {
  const free = opts.distance === undefined && opts.lateral === undefined;
  const offsets = free ? LATERAL_OFFSETS : [opts.lateral ?? 0];
  const depths = free ? FALLBACK_DEPTHS : [DEFAULT_STRIKE_DEPTH];
  // Every placement moves only the recipient: the attacker's segments at each time the strike's
  // depth or the contact check looks at (for each start the overlap pushes it to) are computed once.
  const attackerMemo = new Map<number, Map<number, Float64Array>>();
  let first: ReturnType<typeof placeApartAt> | null = null;
  let grazing: ReturnType<typeof placeApartAt> | null = null;
  // The first placement where the strike is the first contact and nothing else touches before it;
  // failing that, the one where whatever else touches grazes least (at most GRAZE_DEPTH, left to
  // the mocap and reported).
  for (const lateral of offsets) {
    for (const depth of depths) {
      // The first placement is checked to the end of the clip (a miss is a result); the others only
      // until just after the strike, which they must land.
      const r = placeApartAt(def, attackerClip, recipientClip, { ...opts, lateral, depth }, free ? GRAZE_DEPTH : 0, first ? STRIKE_CONTACT_WINDOW + 0.1 : Infinity, attackerMemo);
      if (first && r.contact === null) continue;
      first ??= r;
      const struck = r.contact === null || isStrikeContact(r.scene, r.contact);
      if (struck && r.grazed.contact === null) return { ...r, warnings: [...shallowWarning(r.scene), ...throughWarning(def, r.scene, r.contact)] };
      if (struck && (grazing === null || r.grazed.depth < grazing.grazed.depth)) grazing = r;
      if (r.scene.strikeDepth < depth - 1e-9) break; // no shallower goal changes this placement
    }
  }
  if (grazing) return { ...grazing, warnings: [...shallowWarning(grazing.scene), ...throughWarning(def, grazing.scene, grazing.contact), ...grazeWarning(grazing)] };
  const r = first!;
  const c = r.contact!;
  const warnings = shallowWarning(r.scene);
  warnings.push(
    `the first contact is the attacker's ${BODY_NAMES[c.attackerBody]} on the recipient's ${BODY_NAMES[c.recipientBody]} at ${c.time.toFixed(3)} s, ` +
      `before the strike (${BODY_NAMES[r.scene.strike.body]} at ${r.scene.strikeTime.toFixed(3)} s); the simulation starts there`,
  );
  return { ...r, warnings };
}

/** A body of the recipient this close to its trunk or head (capsule surfaces, metres) covers it: an arm lying on the trunk. */
export const COVER_GAP = 0.02;

/**
 * The strike's first contact on a body of the recipient other than its trunk or head and not lying
 * on them (farther than COVER_GAP: a hand or a forearm in the way; isStrikeContact counts it as
 * the strike): said, as the simulation decides what the limb does then. It may go on through (a
 * kick at 0 degrees on a standing walker meets the swinging hand, 25 cm in front of the belly, at
 * 0.64 s and the belly after it: 33 N s), or stop on a raised guard (the same kick on the shared
 * guard stance, the hand 28 cm in front: 4 N s). Placing such strikes elsewhere was measured and
 * not kept (the walker's blows fell: that kick 33 -> 9 N s).
 */
function throughWarning(def: CharacterDefinition, scene: PlacedScene, c: KinematicContact | null): string[] {
  if (!c || ((TARGET_MASK >> c.recipientBody) & 1) === 1) return [];
  const proxies = capsuleProxies(def);
  const seg = new Float64Array(6 * BODY_COUNT);
  trackSegments(def, proxies, scene.recipient, c.time, seg);
  const b = c.recipientBody;
  let gap = Infinity;
  for (let j = 0; j < BODY_COUNT; j++) {
    if (((TARGET_MASK >> j) & 1) === 0) continue;
    gap = Math.min(gap, Math.sqrt(segmentDistanceSq(seg, 6 * b, seg, 6 * j)) - proxies[7 * b + 6]! - proxies[7 * j + 6]!);
  }
  return gap > COVER_GAP
    ? [`the strike meets the recipient's ${BODY_NAMES[b]} first, at ${c.time.toFixed(3)} s, ${(gap * 100).toFixed(0)} cm before its trunk or head (the simulation decides whether it goes through)`]
    : [];
}

function grazeWarning(r: { grazed: { depth: number; contact: KinematicContact | null } }): string[] {
  const c = r.grazed.contact;
  return c
    ? [`before the strike, the attacker's ${BODY_NAMES[c.attackerBody]} grazes the recipient's ${BODY_NAMES[c.recipientBody]} by ${(r.grazed.depth * 100).toFixed(1)} cm at ${c.time.toFixed(3)} s (the mocap plays through it)`]
    : [];
}

function shallowWarning(scene: PlacedScene): string[] {
  return scene.strikeDepth < DEFAULT_STRIKE_DEPTH - 1e-9
    ? [`the strike reaches only ${(Math.max(0, scene.strikeDepth) * 100).toFixed(1)} cm into the recipient's trunk or head (${(DEFAULT_STRIKE_DEPTH * 100).toFixed(0)} cm asked)`]
    : [];
}

function placeApartAt(
  def: CharacterDefinition, attackerClip: Clip, recipientClip: Clip, opts: SceneOptions, graze: number, afterStrike: number,
  attackerMemo: Map<number, Map<number, Float64Array>>,
) {
  let { attackerStart, recipientStart } = opts;
  const dt = 1 / CONTACT_CHECK_RATE;
  for (;;) {
    let memo = attackerMemo.get(attackerStart);
    if (!memo) attackerMemo.set(attackerStart, (memo = new Map()));
    const scene = placeScene(def, attackerClip, recipientClip, { ...opts, attackerStart, recipientStart }, memo);
    const grazed = { depth: 0, contact: null as KinematicContact | null };
    const contact = firstContact(def, scene, scene.strikeTime + afterStrike, graze, grazed, memo);
    if (contact === null || contact.time > 0 || scene.strikeTime <= dt) return { scene, contact, attackerStart, recipientStart, grazed };
    attackerStart += dt;
    if (!opts.recipientHold) recipientStart += dt;
  }
}
