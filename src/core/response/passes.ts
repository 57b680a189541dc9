/**
 * One simulation pass (paper sections 4 and 5): both characters set from their mocap state at the
 * impact, stepped at the small time step, the recipient under its controller (a weak hold in pass
 * one, the tracking controller after the reaction delay in pass two), the attacker tracking its
 * own clip with a root servo. Records both characters at the display rate.
 *
 * The pass runs wherever the physics is: in the physics worker in the page, in-process in Node. Its
 * spec and record are plain typed arrays, so they cross a worker boundary as transfers.
 */
import { BODY_FRAME_STRIDE, JOINT_COUNT, POSE_JOINT_ROT, POSE_ROOT_ROT, POSE_STRIDE, VEL_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import type { Character } from '../physics/character.ts';
import { CONTACT_CHAR_A, CONTACT_CHARACTER, CONTACT_IMPULSE, CONTACT_KIND, CONTACT_STRIDE, CONTACT_SUBSTEP } from '../physics/constants.ts';
import type { World } from '../physics/world.ts';

/** The simulation's fixed step, seconds: the paper's 0.5 ms, as 1/2040 s so that 1/60 s is exactly 34 substeps. */
export const SIM_DT = 1 / 2040;
/** Display and record rate, Hz. */
export const RECORD_RATE = 60;
/** Controller target updates per recorded frame (120 Hz). */
export const TICKS_PER_FRAME = 2;
export const SUBSTEPS_PER_TICK = Math.round(1 / (SIM_DT * RECORD_RATE * TICKS_PER_FRAME)); // 17
export const CONTROL_RATE = RECORD_RATE * TICKS_PER_FRAME;

export interface RootServo {
  /** Root targets: one pose (POSE layout; only the root is read) per control tick. */
  poses: Float32Array;
  /** Linear servo: natural frequency (rad/s) and damping ratio, scaled by the body's total mass. */
  omega: number;
  zeta: number;
}

export interface PassCharacter {
  /** Mocap state at the impact: POSE_STRIDE and VEL_STRIDE floats. */
  pose: Float32Array;
  vel: Float32Array;
  kp: number;
  kv: number;
  /** Joint targets, 4 * JOINT_COUNT floats per control tick; a single tick is held for the whole pass. */
  targets: Float32Array;
  /** Control ticks during which the character is passive (no joint torques). */
  passiveTicks: number;
  rootServo?: RootServo;
  /** After this many control ticks the character leaves the world (the attacker, once its part is done). */
  activeTicks?: number;
  /** A factor on each joint's gains (JOINT_COUNT floats); default all 1. */
  gainScales?: Float32Array;
}

export interface PassSpec {
  /** Recorded frames, frame 0 at the impact state. */
  frames: number;
  /** Coulomb friction against the ground. */
  friction: number;
  recipient: PassCharacter;
  attacker: PassCharacter | null;
  /** A game's hit: an impulse on a recipient body at the first substep. */
  impulse?: { body: number; point: [number, number, number]; impulse: [number, number, number] };
}

export interface PassRecord {
  frames: number;
  /** frames * POSE_STRIDE and frames * BODY_FRAME_STRIDE floats. */
  recipientPoses: Float32Array;
  recipientBodies: Float32Array;
  /** Sum over joints of the applied torque's magnitude at each frame, N m. */
  torqueNorm: Float32Array;
  /** frames * POSE_STRIDE floats; NaN after the attacker left the world. */
  attackerPoses: Float32Array;
  /** Seconds from the impact to the last substep with contact between the characters (0: none). */
  contactEnd: number;
  /** Whether the characters touched at all during the pass. */
  touched: boolean;
  /** Total impulse the attacker's contacts gave the recipient over the pass, N s, world (x, y, z). */
  impulse: [number, number, number];
  /** Null, or the divergence message; frames after it repeat the last good frame. */
  diverged: string | null;
}

const _vel = new Float64Array(VEL_STRIDE);
const _pose = new Float64Array(POSE_STRIDE);
const _torque = new Float64Array(3 * JOINT_COUNT);
const _pt = new Float64Array(3);
const _f = new Float64Array(3);

function rootServo(c: Character, servo: RootServo, tick: number, mass: number, inertia: number): void {
  c.readState(_pose, _vel);
  const t = Math.min(tick, servo.poses.length / POSE_STRIDE - 1) * POSE_STRIDE;
  const p = servo.poses;
  const kp = servo.omega * servo.omega, kv = 2 * servo.zeta * servo.omega;
  // Target velocity by a forward difference of the targets.
  const tn = Math.min(tick + 1, servo.poses.length / POSE_STRIDE - 1) * POSE_STRIDE;
  for (let a = 0; a < 3; a++) {
    const vt = (p[tn + a]! - p[t + a]!) * CONTROL_RATE;
    _f[a] = mass * (kp * (p[t + a]! - _pose[a]!) + kv * (vt - _vel[a]!));
  }
  _pt[0] = _pose[0]!; _pt[1] = _pose[1]!; _pt[2] = _pose[2]!;
  c.applyForce(0, _pt, _f);
  // Orientation: torque = I (kp * axisAngle(q_t q^-1) - kv * omega), applied as a couple.
  const r = POSE_ROOT_ROT;
  const qx = _pose[r]!, qy = _pose[r + 1]!, qz = _pose[r + 2]!, qw = _pose[r + 3]!;
  const tx = p[t + r]!, ty = p[t + r + 1]!, tz = p[t + r + 2]!, tw = p[t + r + 3]!;
  // e = q_t * conj(q)
  let ex = -tw * qx + tx * qw - ty * qz + tz * qy;
  let ey = -tw * qy + tx * qz + ty * qw - tz * qx;
  let ez = -tw * qz - tx * qy + ty * qx + tz * qw;
  let ew = tw * qw + tx * qx + ty * qy + tz * qz;
  if (ew < 0) {
    ex = -ex; ey = -ey; ez = -ez; ew = -ew;
  }
  const s = Math.hypot(ex, ey, ez);
  const k = s < 1e-9 ? 2 : (2 * Math.atan2(s, ew)) / s;
  const taux = inertia * (kp * ex * k - kv * _vel[3]!);
  const tauy = inertia * (kp * ey * k - kv * _vel[4]!);
  const tauz = inertia * (kp * ez * k - kv * _vel[5]!);
  applyTorque(c, _pt, taux, tauy, tauz);
}

const _a = new Float64Array(3);
const _b = new Float64Array(3);

/** Applies a pure torque (N m, world) to body 0 as two opposite forces 2 * ARM apart. */
function applyTorque(c: Character, at: Float64Array, tx: number, ty: number, tz: number): void {
  const n = Math.hypot(tx, ty, tz);
  if (n < 1e-9) return;
  // u: a unit vector perpendicular to the torque.
  let ux: number, uy: number, uz: number;
  if (Math.abs(tx) < 0.6 * n) {
    ux = 0; uy = tz; uz = -ty;
  } else {
    ux = -tz; uy = 0; uz = tx;
  }
  const un = Math.hypot(ux, uy, uz);
  ux /= un; uy /= un; uz /= un;
  const ARM = 0.1;
  // f = (tau x u) / (2 ARM): forces +f at at + ARM u and -f at at - ARM u give torque tau.
  const fx = (ty * uz - tz * uy) / (2 * ARM), fy = (tz * ux - tx * uz) / (2 * ARM), fz = (tx * uy - ty * ux) / (2 * ARM);
  _a[0] = at[0]! + ARM * ux; _a[1] = at[1]! + ARM * uy; _a[2] = at[2]! + ARM * uz;
  _f[0] = fx; _f[1] = fy; _f[2] = fz;
  c.applyForce(0, _a, _f);
  _b[0] = at[0]! - ARM * ux; _b[1] = at[1]! - ARM * uy; _b[2] = at[2]! - ARM * uz;
  _f[0] = -fx; _f[1] = -fy; _f[2] = -fz;
  c.applyForce(0, _b, _f);
}

function setTick(c: Character, spec: PassCharacter, tick: number): void {
  const stride = 4 * JOINT_COUNT;
  const n = spec.targets.length / stride;
  const i = Math.min(tick, n - 1);
  c.setTargets(spec.targets, i * stride);
  if (tick === 0) c.set({ passive: spec.passiveTicks > 0 });
  else if (tick === spec.passiveTicks) c.set({ passive: false });
}

/** Runs a pass in `world` (which must hold no characters; they are added and freed here). */
export function runPass(world: World, def: CharacterDefinition, spec: PassSpec): PassRecord {
  const frames = spec.frames;
  const rec: PassRecord = {
    frames,
    recipientPoses: new Float32Array(frames * POSE_STRIDE),
    recipientBodies: new Float32Array(frames * BODY_FRAME_STRIDE),
    torqueNorm: new Float32Array(frames),
    attackerPoses: new Float32Array(frames * POSE_STRIDE).fill(NaN),
    contactEnd: 0,
    touched: false,
    impulse: [0, 0, 0],
    diverged: null,
  };
  world.set({ friction: spec.friction });
  const rc = world.addCharacter(def, { kp: spec.recipient.kp, kv: spec.recipient.kv });
  let ac: Character | null = spec.attacker ? world.addCharacter(def, { kp: spec.attacker.kp, kv: spec.attacker.kv }) : null;
  let mass = 0, inertia = 0;
  for (const b of def.bodies) mass += b.mass;
  // A rough whole-body moment for the root servo: m * (0.25 m)^2.
  inertia = mass * 0.0625;
  try {
    if (spec.recipient.gainScales) rc.setGainScales(spec.recipient.gainScales);
    if (ac && spec.attacker?.gainScales) ac.setGainScales(spec.attacker.gainScales);
    rc.setState(spec.recipient.pose, spec.recipient.vel);
    if (ac && spec.attacker) ac.setState(spec.attacker.pose, spec.attacker.vel);
    if (spec.impulse) rc.applyImpulse(spec.impulse.body, spec.impulse.point, spec.impulse.impulse);
    const record = (f: number) => {
      rc.readState(rec.recipientPoses, null, f * POSE_STRIDE);
      rc.readBodies(rec.recipientBodies, f * BODY_FRAME_STRIDE);
      if (ac) ac.readState(rec.attackerPoses, null, f * POSE_STRIDE);
    };
    record(0);
    const ticks = (frames - 1) * TICKS_PER_FRAME;
    let lastGood = 0;
    for (let tick = 0; tick < ticks; tick++) {
      setTick(rc, spec.recipient, tick);
      if (ac && spec.attacker) {
        if (spec.attacker.activeTicks !== undefined && tick >= spec.attacker.activeTicks) {
          ac.free();
          ac = null;
        } else {
          setTick(ac, spec.attacker, tick);
          if (spec.attacker.rootServo) rootServo(ac, spec.attacker.rootServo, tick, mass, inertia);
        }
      }
      const r = world.step(SUBSTEPS_PER_TICK);
      if (!r.ok) {
        rec.diverged = `${r.message} (at ${((tick * SUBSTEPS_PER_TICK) * SIM_DT).toFixed(4)} s into the pass)`;
        break;
      }
      if (world.contactCount > 0) {
        const cs = world.contacts;
        for (let i = 0; i < cs.length; i += CONTACT_STRIDE) {
          if (cs[i + CONTACT_KIND] !== CONTACT_CHARACTER) continue;
          rec.touched = true;
          rec.contactEnd = Math.max(rec.contactEnd, (tick * SUBSTEPS_PER_TICK + cs[i + CONTACT_SUBSTEP]! + 1) * SIM_DT);
          const sign = cs[i + CONTACT_CHAR_A] === rc.handle ? 1 : -1;
          for (let a = 0; a < 3; a++) rec.impulse[a]! += sign * cs[i + CONTACT_IMPULSE + a]!;
        }
      }
      if ((tick + 1) % TICKS_PER_FRAME === 0) {
        const f = (tick + 1) / TICKS_PER_FRAME;
        record(f);
        rc.readTorques(_torque);
        let s = 0;
        for (let j = 0; j < JOINT_COUNT; j++) s += Math.hypot(_torque[3 * j]!, _torque[3 * j + 1]!, _torque[3 * j + 2]!);
        rec.torqueNorm[f] = s;
        lastGood = f;
      }
    }
    // After a divergence, hold the last good frame so the record stays finite.
    for (let f = lastGood + 1; f < frames; f++) {
      rec.recipientPoses.copyWithin(f * POSE_STRIDE, lastGood * POSE_STRIDE, (lastGood + 1) * POSE_STRIDE);
      rec.recipientBodies.copyWithin(f * BODY_FRAME_STRIDE, lastGood * BODY_FRAME_STRIDE, (lastGood + 1) * BODY_FRAME_STRIDE);
    }
  } finally {
    rc.free();
    ac?.free();
  }
  return rec;
}

/** Joint targets of a pose (4 * JOINT_COUNT floats) for PassCharacter.targets. */
export function jointTargetsOf(poses: Float32Array, count: number): Float32Array {
  const stride = 4 * JOINT_COUNT;
  const out = new Float32Array(count * stride);
  for (let i = 0; i < count; i++) out.set(poses.subarray(i * POSE_STRIDE + POSE_JOINT_ROT, i * POSE_STRIDE + POSE_JOINT_ROT + stride), i * stride);
  return out;
}
