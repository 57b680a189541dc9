/**
 * A simulation pass's loop (passes.ts has its spec and record): both characters added to the
 * world, set from their start states, stepped control tick by control tick under their
 * controllers, recorded at the display rate. PassRun can stop after some ticks and carry on from
 * a kept state (pass-head.ts); runPass runs one through.
 */
import { BODY_FRAME_STRIDE, JOINT_COUNT, POSE_ROOT_ROT, POSE_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import { quatMulConjA, quatToRotationVector } from '../motion/quat.ts';
import type { Character } from '../physics/character.ts';
import { CONTACT_BODY_A, CONTACT_BODY_B, CONTACT_CHAR_A, CONTACT_CHARACTER, CONTACT_IMPULSE, CONTACT_KIND, CONTACT_STRIDE, CONTACT_SUBSTEP } from '../physics/constants.ts';
import { nameCharacters, type World } from '../physics/world.ts';
import { Nearness } from './near.ts';
import type { PassCharacter, PassRecord, PassSpec, RootServo } from './passes.ts';
import { CONTROL_RATE, SIM_DT, SUBSTEPS_PER_TICK, TICKS_PER_FRAME } from './rates.ts';

const _torque = new Float64Array(3 * JOINT_COUNT);
const _step = new Float64Array(4);
const _target = new Float64Array(13);

/**
 * Sets the attacker's root servo target for one control tick: the target root pose at the tick and
 * its velocity by a forward difference. The module evaluates the servo at every substep, spread
 * over all bodies, so it stays stable at stiff gains.
 */
function rootServo(c: Character, servo: RootServo, tick: number): void {
  const last = servo.poses.length / POSE_STRIDE - 1;
  const t = Math.min(tick, last) * POSE_STRIDE;
  const tn = Math.min(tick + 1, last) * POSE_STRIDE;
  const p = servo.poses;
  for (let a = 0; a < 7; a++) _target[a] = p[t + a]!;
  for (let a = 0; a < 3; a++) _target[7 + a] = (p[tn + a]! - p[t + a]!) * CONTROL_RATE;
  // Angular velocity (world) from q_next * conj(q): 2 * its vector part / dt, for small steps.
  const r = POSE_ROOT_ROT;
  const qx = p[t + r]!, qy = p[t + r + 1]!, qz = p[t + r + 2]!, qw = p[t + r + 3]!;
  const nx = p[tn + r]!, ny = p[tn + r + 1]!, nz = p[tn + r + 2]!, nw = p[tn + r + 3]!;
  let ex = -nw * qx + nx * qw - ny * qz + nz * qy;
  let ey = -nw * qy + nx * qz + ny * qw - nz * qx;
  let ez = -nw * qz - nx * qy + ny * qx + nz * qw;
  const ew = nw * qw + nx * qx + ny * qy + nz * qz;
  if (ew < 0) {
    ex = -ex; ey = -ey; ez = -ez;
  }
  _target[10] = 2 * ex * CONTROL_RATE;
  _target[11] = 2 * ey * CONTROL_RATE;
  _target[12] = 2 * ez * CONTROL_RATE;
  c.setRootTarget(_target, servo.omega, servo.zeta);
}

/**
 * Each control tick's target angular velocities (3 * JOINT_COUNT per tick, child frame, rad/s):
 * the rotation from one tick's target to the next, as an axis-angle, times CONTROL_RATE; the last
 * tick's is zero.
 */
export function targetVelocities(targets: Float32Array): Float64Array {
  const stride = 4 * JOINT_COUNT;
  const n = targets.length / stride;
  const out = new Float64Array(n * 3 * JOINT_COUNT);
  for (let i = 0; i + 1 < n; i++) {
    for (let j = 0; j < JOINT_COUNT; j++) {
      const a = i * stride + 4 * j, o = (i * JOINT_COUNT + j) * 3;
      // conj(qa) * qb: the step in qa's (the child's) frame, as a rotation vector.
      quatMulConjA(targets, a, targets, a + stride, _step, 0);
      quatToRotationVector(_step, 0, out, o);
      for (let c = 0; c < 3; c++) out[o + c]! *= CONTROL_RATE;
    }
  }
  return out;
}

function setTick(c: Character, spec: PassCharacter, tick: number, velocities: Float64Array | null): void {
  const stride = 4 * JOINT_COUNT;
  const n = spec.targets.length / stride;
  const i = Math.min(tick, n - 1);
  c.setTargets(spec.targets, i * stride);
  if (velocities) c.setTargetVelocities(velocities, i * 3 * JOINT_COUNT);
  if (tick === 0) c.set({ passive: spec.passiveTicks > 0 });
  else if (tick === spec.passiveTicks) c.set({ passive: false });
}

/** Runs a pass in `world` (which must hold no characters; they are added and freed here). */
export function runPass(world: World, def: CharacterDefinition, spec: PassSpec): PassRecord {
  const run = PassRun.fresh(world, def, spec);
  try {
    run.advance(run.ticks);
  } finally {
    run.close();
  }
  return run.rec;
}

/** What a pass's loop carries from one control tick to the next besides the world (a kept head's, pass-head.ts). */
export interface PassState {
  tick: number;
  coarse: boolean;
  lastGood: number;
  attackerIn: boolean;
  nearness: Nearness | null;
}

/**
 * A pass in progress: its characters in the world, its record so far and its loop's state.
 * runPass runs one through; pass-head.ts stops one after its first ticks, keeps it, and resumes it.
 */
export class PassRun {
  readonly rec: PassRecord;
  /** Control ticks of the whole pass. */
  readonly ticks: number;
  tick = 0;
  coarse = false;
  lastGood = 0;
  #rc: Character;
  #ac: Character | null;
  readonly #coarseTickSteps: number;
  readonly #coarseDt: number;
  readonly #rVel: Float64Array | null;
  readonly #aVel: Float64Array | null;
  #nearness: Nearness | null;

  private constructor(readonly world: World, readonly def: CharacterDefinition, readonly spec: PassSpec, withAttacker: boolean) {
    const frames = spec.frames;
    this.ticks = (frames - 1) * TICKS_PER_FRAME;
    this.rec = {
      frames,
      recipientPoses: new Float32Array(frames * POSE_STRIDE),
      recipientBodies: new Float32Array(frames * BODY_FRAME_STRIDE),
      torqueNorm: new Float32Array(frames),
      attackerPoses: new Float32Array(frames * POSE_STRIDE).fill(NaN),
      contactEnd: 0,
      touched: false,
      impulse: [0, 0, 0],
      blowImpulse: [0, 0, 0],
      diverged: null,
      steps: { one: 0, two: 0 },
      resumedTicks: 0,
    };
    this.#coarseTickSteps = (spec.coarseSteps ?? 6) / TICKS_PER_FRAME;
    if (!Number.isInteger(this.#coarseTickSteps) || this.#coarseTickSteps < 1) {
      throw new Error(`Burst.Pass: coarseSteps: expected an even whole number of steps a frame, got ${spec.coarseSteps}`);
    }
    this.#coarseDt = 1 / (CONTROL_RATE * this.#coarseTickSteps);
    this.#rVel = spec.recipient.feedForward ? targetVelocities(spec.recipient.targets) : null;
    this.#aVel = spec.attacker?.feedForward ? targetVelocities(spec.attacker.targets) : null;
    this.#nearness = spec.attacker && spec.coarseAfter !== undefined ? new Nearness(def) : null;
    world.set({ friction: spec.friction });
    this.#rc = world.addCharacter(scaledDefinition(def, spec.recipient.massScales), { kp: spec.recipient.kp, kv: spec.recipient.kv });
    this.#ac = withAttacker && spec.attacker
      ? world.addCharacter(scaledDefinition(def, spec.attacker.massScales), { kp: spec.attacker.kp, kv: spec.attacker.kv })
      : null;
    try {
      if (spec.recipient.gainScales) this.#rc.setGainScales(spec.recipient.gainScales);
      if (this.#ac && spec.attacker?.gainScales) this.#ac.setGainScales(spec.attacker.gainScales);
    } catch (e) {
      this.close();
      throw e;
    }
  }

  /** A pass from its spec's start states. */
  static fresh(world: World, def: CharacterDefinition, spec: PassSpec): PassRun {
    const run = new PassRun(world, def, spec, true);
    try {
      run.#rc.setState(spec.recipient.pose, spec.recipient.vel);
      if (run.#ac && spec.attacker) run.#ac.setState(spec.attacker.pose, spec.attacker.vel);
      if (spec.impulse) run.#rc.applyImpulse(spec.impulse.body, spec.impulse.point, spec.impulse.impulse);
      run.#record(0);
    } catch (e) {
      run.close();
      throw e;
    }
    return run;
  }

  /**
   * A pass that carries on from a kept one's state: `snapshot` of its world (taken with the
   * characters `state.attackerIn` says), its record's first `recorded` frames and its loop's state.
   */
  static resumed(world: World, def: CharacterDefinition, spec: PassSpec, state: PassState, snapshot: Float64Array, kept: PassRecord, recorded: number): PassRun {
    const run = new PassRun(world, def, spec, state.attackerIn);
    try {
      world.restore(snapshot);
      run.tick = state.tick;
      run.coarse = state.coarse;
      run.lastGood = state.lastGood;
      run.#nearness = state.nearness ? state.nearness.clone(def) : null;
      // Passive as the pass's own ticks left it (setTick sets it at tick 0 and at passiveTicks).
      run.#rc.set({ passive: state.tick < spec.recipient.passiveTicks });
      if (run.#ac && spec.attacker) run.#ac.set({ passive: state.tick < spec.attacker.passiveTicks });
      if (run.coarse) world.set({ dt: run.#coarseDt });
      const r = run.rec;
      r.recipientPoses.set(kept.recipientPoses.subarray(0, recorded * POSE_STRIDE));
      r.recipientBodies.set(kept.recipientBodies.subarray(0, recorded * BODY_FRAME_STRIDE));
      r.torqueNorm.set(kept.torqueNorm.subarray(0, recorded));
      r.attackerPoses.set(kept.attackerPoses.subarray(0, recorded * POSE_STRIDE));
      r.contactEnd = kept.contactEnd;
      r.touched = kept.touched;
      r.impulse = [...kept.impulse];
      r.blowImpulse = [...kept.blowImpulse];
      r.resumedTicks = state.tick;
    } catch (e) {
      run.close();
      throw e;
    }
    return run;
  }

  /** The loop's state now (for a kept head; the nearness is copied). */
  state(): PassState {
    return { tick: this.tick, coarse: this.coarse, lastGood: this.lastGood, attackerIn: this.#ac !== null, nearness: this.#nearness?.clone(this.def) ?? null };
  }

  #record(f: number): void {
    const rec = this.rec;
    this.#rc.readState(rec.recipientPoses, null, f * POSE_STRIDE);
    this.#rc.readBodies(rec.recipientBodies, f * BODY_FRAME_STRIDE);
    if (this.#ac) this.#ac.readState(rec.attackerPoses, null, f * POSE_STRIDE);
  }

  /** Runs control ticks until `end` (at most the pass's ticks) or a divergence (rec.diverged). */
  advance(end: number): void {
    const { world, spec, rec } = this;
    const rc = this.#rc;
    const last = Math.min(end, this.ticks);
    while (this.tick < last && rec.diverged === null) {
      const tick = this.tick;
      const t = tick * SUBSTEPS_PER_TICK * SIM_DT;
      setTick(rc, spec.recipient, tick, this.#rVel);
      const ac = this.#ac;
      if (ac && spec.attacker) {
        const leave = spec.attacker.activeTicks !== undefined && tick >= spec.attacker.activeTicks;
        const done = spec.attacker.leaveAfterContact !== undefined && rec.touched && tick >= (spec.attacker.stayTicks ?? 0) &&
          t - rec.contactEnd >= spec.attacker.leaveAfterContact;
        if (leave || done) {
          ac.free();
          this.#ac = null;
        } else {
          setTick(ac, spec.attacker, tick, this.#aVel);
          if (spec.attacker.rootServo) rootServo(ac, spec.attacker.rootServo, tick);
        }
      }
      // Once the contact is over, a tick with the attacker gone or out of reach needs no fine step.
      if (spec.coarseAfter !== undefined) {
        const near = this.#ac !== null && this.#nearness!.near(rc, this.#ac);
        const c = !near && t - rec.contactEnd >= spec.coarseAfter;
        if (c !== this.coarse) {
          this.coarse = c;
          world.set({ dt: c ? this.#coarseDt : SIM_DT });
        }
      }
      const dt = this.coarse ? this.#coarseDt : SIM_DT;
      const n = this.coarse ? this.#coarseTickSteps : SUBSTEPS_PER_TICK;
      if (this.#ac) rec.steps.two += n;
      else rec.steps.one += n;
      const r = world.step(n);
      if (!r.ok) {
        const names = new Map(this.#ac ? [[rc.handle, 'the recipient'], [this.#ac.handle, 'the attacker']] : [[rc.handle, 'the recipient']]);
        rec.diverged = `${nameCharacters(r.message, names)} (at ${t.toFixed(4)} s into the pass)`;
        break;
      }
      if (world.contactCount > 0) {
        const cs = world.contacts;
        for (let i = 0; i < cs.length; i += CONTACT_STRIDE) {
          if (cs[i + CONTACT_KIND] !== CONTACT_CHARACTER) continue;
          rec.touched = true;
          rec.contactEnd = Math.max(rec.contactEnd, t + (cs[i + CONTACT_SUBSTEP]! + 1) * dt);
          const sign = cs[i + CONTACT_CHAR_A] === rc.handle ? 1 : -1;
          for (let a = 0; a < 3; a++) rec.impulse[a]! += sign * cs[i + CONTACT_IMPULSE + a]!;
          const by = cs[i + (sign > 0 ? CONTACT_BODY_B : CONTACT_BODY_A)]!;
          if (spec.blow && t < spec.blow.window && spec.blow.bodies.includes(by)) for (let a = 0; a < 3; a++) rec.blowImpulse[a]! += sign * cs[i + CONTACT_IMPULSE + a]!;
        }
      }
      this.tick = tick + 1;
      if (this.tick % TICKS_PER_FRAME === 0) {
        const f = this.tick / TICKS_PER_FRAME;
        this.#record(f);
        rc.readTorques(_torque);
        let s = 0;
        for (let j = 0; j < JOINT_COUNT; j++) s += Math.hypot(_torque[3 * j]!, _torque[3 * j + 1]!, _torque[3 * j + 2]!);
        rec.torqueNorm[f] = s;
        this.lastGood = f;
      }
    }
  }

  /** Frees the characters and leaves the world at the fine step; after a divergence, the record holds its last good frame. */
  close(): void {
    const rec = this.rec;
    if (this.coarse) {
      this.world.set({ dt: SIM_DT });
      this.coarse = false;
    }
    if (this.tick >= this.ticks || rec.diverged !== null) {
      for (let f = this.lastGood + 1; f < rec.frames; f++) {
        rec.recipientPoses.copyWithin(f * POSE_STRIDE, this.lastGood * POSE_STRIDE, (this.lastGood + 1) * POSE_STRIDE);
        rec.recipientBodies.copyWithin(f * BODY_FRAME_STRIDE, this.lastGood * BODY_FRAME_STRIDE, (this.lastGood + 1) * BODY_FRAME_STRIDE);
      }
    }
    this.#rc.free();
    this.#ac?.free();
    this.#ac = null;
  }
}

/** `def` with each body's mass and inertia times scales[b] (def itself when there are no scales). */
export function scaledDefinition(def: CharacterDefinition, scales: Float32Array | undefined): CharacterDefinition {
  if (!scales || scales.every((v) => v === 1)) return def;
  const bodies = def.bodies.map((b, i) => {
    const k = scales[i] ?? 1;
    return { ...b, mass: b.mass * k, inertia: [b.inertia[0] * k, b.inertia[1] * k, b.inertia[2] * k] as [number, number, number] };
  });
  return { ...def, name: `${def.name} (scaled)`, bodies, totalMass: bodies.reduce((s, b) => s + b.mass, 0) };
}
