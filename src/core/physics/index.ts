/**
 * Burst's physics: Bullet's btMultiBody compiled to WebAssembly (wasm/build.sh), with the paper's
 * inertia-scaled PD servo and foot contact evaluated inside wasm at every substep.
 *
 * ```ts
 * const physics = await loadPhysics();          // Node: reads the file; page/worker: fetches the URL
 * const world = physics.createWorld({ friction: 1.0 });            // dt 0.0005 s, ground y = 0
 * const a = world.addCharacter(HUMANOID, { kp: 1000, kv: 60 });    // PD on; passive: true for a ragdoll
 * a.setState(pose, vel);              // POSE_STRIDE + VEL_STRIDE numbers (layout.ts), e.g. a clip frame
 * a.setTargets(pose, POSE_JOINT_ROT); // 15 joint target quaternions
 * a.applyImpulse(2, [0, 1.3, 0.1], [0, 0, -40]);  // N s at a world point on the chest
 * b.setRootTarget(rootTarget13, 25, 1);  // a mocap-following root: position, rotation, velocities
 * a.readTorques(torques);             // 15 x 3, N m, child frame, as applied in the last substep
 * const snap = world.snapshot();      // bit-exact; world.restore(snap) to start pass two
 * const r = world.step(66);           // 66 substeps; r.ok false if it diverged (then restore)
 * world.contacts;                     // CONTACT_STRIDE records of those substeps (constants.ts)
 * a.readState(poseOut, velOut); a.readBodies(bodiesOut);   // BODY_FRAME_STRIDE, pivots, as fk.ts
 * world.free();                       // MUST be called: frees its characters too
 * ```
 *
 * Frames: Y up, right-handed; quaternions (x, y, z, w); metres, seconds, radians, kg.
 * The controller: tau = I (kp * e - kv * omega) at each ball joint, in the child frame, where e is
 * the axis-angle vector of q^-1 * q_target (current to target child frame), omega the joint's
 * angular velocity relative to its parent, and I the inertia about the pivot of the outboard
 * subtree in the rest pose ('subtree', default) or of the child body alone ('body').
 * Contacts are penalty forces (see WorldOptions): ground contacts analytic against the plane;
 * between characters Bullet's narrowphase on capsules and boxes, after bounding-box tests. No
 * contact between two bodies of one character unless selfCollision is on (opt-in; never with the
 * parent; a ragdoll at rest with it can creep into a slow jitter, so it is off). Each contact point's
 * stiffness is capped by its body's effective mass and its damping is implicit; the servo is
 * implicit through a hook in Bullet's articulated-body algorithm (the stiffness and damping terms
 * join the joint inertia, wasm/build.sh): any gain is stable. The servo uses the rest-pose inertia,
 * so distal joints sag about g / (kp d) under gravity (d: COM distance from the pivot); the ankles
 * (the foot is light) need a gain scale of ~200 to hold a standing body.
 * physicsFingerprint(physics) hashes a fixed scenario: equal in Node, the page and a worker.
 */
import { instantiate, Heap, type PhysicsSource } from './module.ts';
import { World, type WorldOptions } from './world.ts';

export { World, type WorldOptions, type StepResult, type AddCharacterOptions, type ContactOptions } from './world.ts';
export { Character, type CharacterOptions } from './character.ts';
export type { PhysicsSource } from './module.ts';
export * from './constants.ts';
export { encodeDefinition } from './definition.ts';
export { physicsFingerprint } from './fingerprint.ts';

/** One instance of the wasm module: its memory holds every world created from it. */
export class Physics {
  #heap: Heap;

  /** Internal: use loadPhysics. */
  constructor(heap: Heap) {
    this.#heap = heap;
  }

  /** Creates a world. The World MUST be freed with free(). */
  createWorld(options: WorldOptions = {}): World {
    return new World(this.#heap, options);
  }

  /** Bytes of the module's heap in use (malloc'd and not freed): for leak checks. */
  heapUsed(): number {
    return this.#heap.raw.bw_heap_used();
  }

  /** Bytes of the module's linear memory. */
  memoryBytes(): number {
    return this.#heap.raw.memory.buffer.byteLength;
  }

  /** The module's API version (bw_version). */
  get version(): number {
    return this.#heap.raw.bw_version();
  }
}

/**
 * Loads the physics module. `source`: the module's bytes, a compiled WebAssembly.Module, or a URL
 * or path to burst_physics.wasm; default: wasm/dist/burst_physics.wasm next to this package
 * (a file read under Node, a fetch in the page or a worker).
 */
export async function loadPhysics(source?: PhysicsSource): Promise<Physics> {
  const raw = await instantiate(source);
  return new Physics(new Heap(raw));
}
