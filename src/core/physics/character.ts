/**
 * A simulated character: one btMultiBody in a World, built from a CharacterDefinition.
 *
 * Arrays follow src/core/character/layout.ts: a pose is POSE_STRIDE numbers (root pivot position,
 * root rotation x y z w, then each joint's rotation of the child frame relative to the parent); a
 * velocity is VEL_STRIDE numbers (root pivot linear velocity and root angular velocity, world;
 * then each joint's angular velocity relative to its parent, in the child frame); body transforms
 * are BODY_FRAME_STRIDE numbers (each body frame's origin, its joint pivot, then its rotation), the
 * same as the kinematic forward kinematics (src/core/motion/fk.ts) of the same pose. Metres,
 * seconds, radians; Y up. Every call copies through the module's transfer buffer: the caller owns
 * its arrays and nothing here allocates per call.
 */
import { C } from './constants.ts';
import type { Heap } from './module.ts';

export interface CharacterOptions {
  /** PD proportional gain, s^-2 (the torque is I * (kp * error - kv * omega)). Default 1000. */
  kp?: number;
  /** PD derivative gain, s^-1. Default 60. */
  kv?: number;
  /** true: no joint torques at all (a ragdoll). Default false. */
  passive?: boolean;
  /**
   * The inertia I that scales each joint's PD torque, about the joint pivot in the child frame:
   * 'subtree' (default) the whole outboard subtree in the rest pose; 'body' the child body alone.
   */
  inertia?: 'body' | 'subtree';
  /** true: the root is held where it is (its velocity zeroed every substep). Default false. */
  rootFixed?: boolean;
  /** Each joint torque's magnitude is clamped to this, N m. Default 1e9 (no clamp). */
  maxTorque?: number;
  /**
   * true: its bodies collide with each other (never a body with its parent, nor two bodies whose
   * shapes come within 1 cm in the rest pose), with the character-contact model. Default false.
   */
  selfCollision?: boolean;
}

/** Internal: what a Character needs from its world. */
export interface CharacterHost {
  heap: Heap;
  assertLive(what: string): void;
  forget(character: Character): void;
}

type Out = Float32Array | Float64Array;

export class Character {
  /** The module's handle for this character (appears in contact records). */
  readonly handle: number;
  readonly bodyCount: number;
  readonly jointCount: number;
  /** Numbers in a pose (7 + 4 * joints) and in a velocity (6 + 3 * joints). */
  readonly poseStride: number;
  readonly velStride: number;
  #host: CharacterHost;
  #freed = false;

  /** Internal: use World.addCharacter. */
  constructor(host: CharacterHost, handle: number, bodyCount: number) {
    this.#host = host;
    this.handle = handle;
    this.bodyCount = bodyCount;
    this.jointCount = bodyCount - 1;
    this.poseStride = 7 + 4 * this.jointCount;
    this.velStride = 6 + 3 * this.jointCount;
  }

  get freed(): boolean {
    return this.#freed;
  }

  #live(what: string): Heap {
    if (this.#freed) throw new Error(`Burst.Physics: Character.${what}: the character was freed`);
    this.#host.assertLive(`Character.${what}`);
    return this.#host.heap;
  }

  #input(heap: Heap, what: string, field: string, src: ArrayLike<number>, offset: number, count: number, at: number): void {
    if (offset < 0 || src.length < offset + count) {
      throw new Error(`Burst.Physics: Character.${what}: ${field} holds ${src.length} numbers, need ${count} from offset ${offset}`);
    }
    const f = heap.f64();
    const base = heap.scratch / 8 + at;
    for (let i = 0; i < count; i++) {
      const v = src[offset + i]!;
      if (!Number.isFinite(v)) {
        throw new Error(`Burst.Physics: Character.${what}: ${field}[${offset + i}]: expected a finite number, got ${v}`);
      }
      f[base + i] = v;
    }
  }

  #output(heap: Heap, what: string, field: string, dst: Out, offset: number, count: number, at: number): void {
    if (offset < 0 || dst.length < offset + count) {
      throw new Error(`Burst.Physics: Character.${what}: ${field} holds ${dst.length} numbers, need ${count} from offset ${offset}`);
    }
    const base = heap.scratch / 8 + at;
    const f = heap.f64();
    // A loop rather than set(subarray(...)): no view object per call.
    for (let i = 0; i < count; i++) dst[offset + i] = f[base + i]!;
  }

  /**
   * Sets the whole state: a pose (poseStride numbers from poseOffset) and optionally a velocity
   * (velStride numbers; omitted or null means at rest). Friction anchors restart.
   */
  setState(pose: ArrayLike<number>, vel?: ArrayLike<number> | null, poseOffset = 0, velOffset = 0): void {
    const heap = this.#live('setState');
    this.#input(heap, 'setState', 'pose', pose, poseOffset, this.poseStride, 0);
    if (vel) this.#input(heap, 'setState', 'velocity', vel, velOffset, this.velStride, 256);
    const p = heap.scratch;
    heap.check(heap.raw.bw_character_set_state(this.handle, p, vel ? p + 256 * 8 : 0), 'Character.setState');
  }

  /** Reads the pose (and the velocity, if given) into the caller's arrays. */
  readState(pose: Out | null, vel?: Out | null, poseOffset = 0, velOffset = 0): void {
    const heap = this.#live('readState');
    const p = heap.scratch;
    heap.check(heap.raw.bw_character_read_state(this.handle, p, p + 256 * 8), 'Character.readState');
    if (pose) this.#output(heap, 'readState', 'pose', pose, poseOffset, this.poseStride, 0);
    if (vel) this.#output(heap, 'readState', 'velocity', vel, velOffset, this.velStride, 256);
  }

  /** Reads every body's world transform (7 numbers each: pivot position, rotation x y z w). */
  readBodies(out: Out, offset = 0): void {
    const heap = this.#live('readBodies');
    heap.check(heap.raw.bw_character_read_bodies(this.handle, heap.scratch), 'Character.readBodies');
    this.#output(heap, 'readBodies', 'out', out, offset, 7 * this.bodyCount, 0);
  }

  /**
   * Sets the PD targets: 4 * jointCount numbers from `offset`, each joint's target rotation (child
   * relative to parent, x y z w). A pose works directly with offset POSE_JOINT_ROT (+ its start).
   */
  setTargets(quats: ArrayLike<number>, offset = 0): void {
    const heap = this.#live('setTargets');
    this.#input(heap, 'setTargets', 'quats', quats, offset, 4 * this.jointCount, 0);
    heap.check(heap.raw.bw_character_set_targets(this.handle, heap.scratch), 'Character.setTargets');
  }

  /**
   * Sets each joint's target angular velocity: 3 * jointCount numbers from `offset`, rad/s, child
   * frame (as readState's joint velocities); all 0 by default. The PD damps the difference from
   * it, so a joint whose target moves (a clip played back) follows it without lagging behind.
   */
  setTargetVelocities(velocities: ArrayLike<number>, offset = 0): void {
    const heap = this.#live('setTargetVelocities');
    this.#input(heap, 'setTargetVelocities', 'velocities', velocities, offset, 3 * this.jointCount, 0);
    heap.check(heap.raw.bw_character_set_target_velocities(this.handle, heap.scratch), 'Character.setTargetVelocities');
  }

  /** A factor (>= 0) on each joint's kp and kv, jointCount numbers; all 1 by default. */
  setGainScales(scales: ArrayLike<number>, offset = 0): void {
    const heap = this.#live('setGainScales');
    this.#input(heap, 'setGainScales', 'scales', scales, offset, this.jointCount, 0);
    heap.check(heap.raw.bw_character_set_gain_scales(this.handle, heap.scratch), 'Character.setGainScales');
  }

  /** The torque each joint applied to its child in the last substep: 3 * jointCount numbers, N m, child frame. */
  readTorques(out: Out, offset = 0): void {
    const heap = this.#live('readTorques');
    heap.check(heap.raw.bw_character_read_torques(this.handle, heap.scratch), 'Character.readTorques');
    this.#output(heap, 'readTorques', 'out', out, offset, 3 * this.jointCount, 0);
  }

  /** Sets controller options; unspecified ones keep their values. */
  set(options: CharacterOptions): void {
    const heap = this.#live('set');
    const set = (id: number, v: number, name: string) =>
      heap.check(heap.raw.bw_character_set_param(this.handle, id, v), `Character.set(${name})`);
    if (options.kp !== undefined) set(C.kp, options.kp, 'kp');
    if (options.kv !== undefined) set(C.kv, options.kv, 'kv');
    if (options.maxTorque !== undefined) set(C.maxTorque, options.maxTorque, 'maxTorque');
    if (options.passive !== undefined) set(C.passive, options.passive ? 1 : 0, 'passive');
    if (options.rootFixed !== undefined) set(C.rootFixed, options.rootFixed ? 1 : 0, 'rootFixed');
    if (options.selfCollision !== undefined) set(C.selfCollision, options.selfCollision ? 1 : 0, 'selfCollision');
    if (options.inertia !== undefined) {
      if (options.inertia !== 'body' && options.inertia !== 'subtree') {
        throw new Error(`Burst.Physics: Character.set: inertia: expected 'body' or 'subtree', got ${String(options.inertia)}`);
      }
      set(C.inertiaMode, options.inertia === 'body' ? 0 : 1, 'inertia');
    }
  }

  /** The current controller options. */
  get options(): Required<CharacterOptions> {
    const heap = this.#live('options');
    const g = (id: number) => heap.raw.bw_character_get_param(this.handle, id);
    return {
      kp: g(C.kp),
      kv: g(C.kv),
      passive: g(C.passive) !== 0,
      inertia: g(C.inertiaMode) === 0 ? 'body' : 'subtree',
      rootFixed: g(C.rootFixed) !== 0,
      maxTorque: g(C.maxTorque),
      selfCollision: g(C.selfCollision) !== 0,
    };
  }

  /**
   * Drives the root toward a moving target every substep (for a character that follows motion
   * capture): `target` holds 13 numbers from `offset`: root pivot position (3), rotation (4, x y z
   * w), linear velocity (3), angular velocity (3), world frame. The target moves on at those
   * velocities until the next call. The servo (natural frequency omega rad/s, damping ratio zeta)
   * acts as a rigid acceleration field over every body, so it moves the whole body as one and
   * leaves the joints to the joint servo. omega 0 (or clearRootTarget) turns it off. A setting:
   * snapshots do not hold it.
   */
  setRootTarget(target: ArrayLike<number>, omega: number, zeta = 1, offset = 0): void {
    const heap = this.#live('setRootTarget');
    this.#input(heap, 'setRootTarget', 'target', target, offset, 13, 0);
    if (!(Number.isFinite(omega) && omega >= 0)) {
      throw new Error(`Burst.Physics: Character.setRootTarget: omega: expected a finite number >= 0 rad/s, got ${omega}`);
    }
    if (!(Number.isFinite(zeta) && zeta >= 0)) {
      throw new Error(`Burst.Physics: Character.setRootTarget: zeta: expected a finite number >= 0, got ${zeta}`);
    }
    heap.check(heap.raw.bw_character_set_root_target(this.handle, heap.scratch, omega, zeta), 'Character.setRootTarget');
  }

  /** Turns the root servo off. */
  clearRootTarget(): void {
    const heap = this.#live('clearRootTarget');
    const f = heap.f64();
    const base = heap.scratch / 8;
    f.fill(0, base, base + 13);
    f[base + 6] = 1;
    heap.check(heap.raw.bw_character_set_root_target(this.handle, heap.scratch, 0, 0), 'Character.clearRootTarget');
  }

  /** An impulse (N s, world) on `body` at a world point, applied during the first substep of the next step. */
  applyImpulse(body: number, point: ArrayLike<number>, impulse: ArrayLike<number>): void {
    this.#load('applyImpulse', body, point, impulse, true);
  }

  /** A force (N, world) on `body` at a world point, applied during every substep of the next step call. */
  applyForce(body: number, point: ArrayLike<number>, force: ArrayLike<number>): void {
    this.#load('applyForce', body, point, force, false);
  }

  #load(what: string, body: number, point: ArrayLike<number>, v: ArrayLike<number>, impulse: boolean): void {
    const heap = this.#live(what);
    if (!(Number.isInteger(body) && body >= 0 && body < this.bodyCount)) {
      throw new Error(`Burst.Physics: Character.${what}: body: expected 0 to ${this.bodyCount - 1}, got ${body}`);
    }
    this.#input(heap, what, 'point', point, 0, 3, 0);
    this.#input(heap, what, impulse ? 'impulse' : 'force', v, 0, 3, 3);
    const r = impulse
      ? heap.raw.bw_character_apply_impulse(this.handle, body, heap.scratch)
      : heap.raw.bw_character_apply_force(this.handle, body, heap.scratch);
    heap.check(r, `Character.${what}`);
  }

  /** Destroys the character in the module. MUST be called (or its World freed); idempotent. */
  free(): void {
    if (this.#freed) return;
    this.#freed = true;
    this.#host.forget(this);
    if (!this.#host.heap || this.handle === 0) return;
    this.#host.heap.raw.bw_character_destroy(this.handle);
  }

  /** Internal: the world was freed, which destroyed this character in the module. */
  markFreed(): void {
    this.#freed = true;
  }
}
