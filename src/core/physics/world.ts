/**
 * A physics world: gravity, a fixed time step, a ground plane (y = groundY, normal +Y) and up to 8
 * characters that collide with the ground and with each other (never a body with its parent, nor
 * two bodies of one character). See index.ts for the whole API.
 */
import { SUPPORT_BODIES } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import { Character, type CharacterHost, type CharacterOptions } from './character.ts';
import { BW_DIVERGED, CONTACT_STRIDE, W } from './constants.ts';
import { encodeDefinition } from './definition.ts';
import type { Heap } from './module.ts';

export interface ContactOptions {
  /** N/m per contact point (> 0). */
  stiffness?: number;
  /** N s/m per contact point (>= 0). */
  damping?: number;
}

export interface WorldOptions {
  /** m/s^2, default [0, -9.81, 0]. */
  gravity?: [number, number, number];
  /** The fixed substep, s, in (0, 0.05]; default 0.0005 (the paper's). */
  dt?: number;
  /** Height of the ground plane, m, default 0. */
  groundY?: number;
  /** false: no ground at all. Default true. */
  ground?: boolean;
  /** Coulomb friction against the ground, default 1.0 (the paper: 1.0 in pass one, 0.5 in pass two). */
  friction?: number;
  /**
   * The feet (support bodies): penalty springs at the box corners (default 3e5 N/m, 600 N s/m per
   * point), plus friction against spinning about the normal: a torque -spinDamping * omega_y
   * (default 2 N m s/rad), capped at friction * normal force * spinRadius (default 0.05 m).
   */
  foot?: ContactOptions & { spinDamping?: number; spinRadius?: number };
  /**
   * Other bodies on the ground, per point (default 1e7 N/m, 3000 N s/m). Every stiffness is capped
   * per point at k / (1 + k dt^2 s), s the point's share of its body's inverse effective mass, so
   * that no setting can make a light body unstable; damping is integrated implicitly.
   */
  body?: ContactOptions;
  /** Character against character, per point (default 5e4 N/m, 300 N s/m, friction 0.5). */
  character?: ContactOptions & { friction?: number };
  /**
   * Ground friction springs (the stick phase of Coulomb friction): their stiffness and damping as a
   * fraction of the normal ones, in (0, 1]; default 0.3.
   */
  tangentRatio?: number;
  /**
   * true (default): in a substep without contacts, each character's momentum changes by exactly the
   * external impulses (a rigid-twist correction of the integrator's first-order drift).
   */
  momentumProjection?: boolean;
  /**
   * The mass a foot's ground contact is integrated against (its stiffness caps, implicit damping
   * and friction spring): 'foot' (default) the foot's own; 'articulated' the whole character's
   * through its joints, at each contact point, from the character's apparent inverse inertia at the
   * foot (J M^-1 J^T, M as the last articulated-body pass solved it, the stable PD's terms in it: a
   * foot under a stiff ankle carries the leg and the body above it, and does not rock freely on its
   * corners). 'articulated' keeps a standing character up at steps of 1 to 4 ms, where against the
   * foot's own mass the contact softens until it topples within 2 s (bench/game-step.bench.ts); it
   * costs six Jacobians and six solves per foot every 8 ms of simulated time. Snapshots carry it.
   */
  contactMass?: 'foot' | 'articulated';
  /** Divergence bounds: a body faster than these stops the step (defaults 100 m/s, 500 rad/s). */
  maxLinearSpeed?: number;
  maxAngularSpeed?: number;
  /** Record contacts into World.contacts during step. Default true. */
  recordContacts?: boolean;
}

export interface AddCharacterOptions extends CharacterOptions {
  /** Bodies that get the paper's foot contact model; default SUPPORT_BODIES (the feet). */
  supportBodies?: readonly number[];
}

/**
 * A step's error text with each `character N` (the module's handle, which grows as characters are
 * added and freed, so it differs between runs) replaced by the name `names` gives that handle, e.g.
 * "the recipient"; a handle it does not know becomes "a character". Makes a divergence message as
 * deterministic as the frames.
 */
export function nameCharacters(message: string, names: ReadonlyMap<number, string>): string {
  return message.replace(/\bcharacter (\d+)\b/g, (_, h: string) => names.get(Number(h)) ?? 'a character');
}

/** The result of World.step. */
export type StepResult =
  | { ok: true; substeps: number }
  | { ok: false; diverged: true; substeps: number; message: string };

export class World {
  /** The module's handle for this world. */
  readonly handle: number;
  #heap: Heap;
  #freed = false;
  #characters: Character[] = [];
  #host: CharacterHost;

  /** Internal: use Physics.createWorld. */
  constructor(heap: Heap, options: WorldOptions = {}) {
    this.#heap = heap;
    const h = heap.raw.bw_world_create();
    if (!h) throw new Error(`Burst.Physics: createWorld: ${heap.lastError()}`);
    this.handle = h;
    this.#host = {
      heap,
      assertLive: (what: string) => {
        if (this.#freed) throw new Error(`Burst.Physics: ${what}: its world was freed`);
      },
      forget: (c: Character) => {
        const i = this.#characters.indexOf(c);
        if (i >= 0) this.#characters.splice(i, 1);
      },
    };
    try {
      this.set(options);
    } catch (e) {
      heap.raw.bw_world_destroy(h);
      this.#freed = true;
      throw e;
    }
  }

  #live(what: string): Heap {
    if (this.#freed) throw new Error(`Burst.Physics: World.${what}: the world was freed`);
    return this.#heap;
  }

  /** Changes world options (e.g. friction between passes); unspecified ones keep their values. */
  set(o: WorldOptions): void {
    const heap = this.#live('set');
    const set = (id: number, v: number | boolean | undefined, name: string) => {
      if (v === undefined) return;
      const n = typeof v === 'boolean' ? (v ? 1 : 0) : v;
      if (typeof n !== 'number' || !Number.isFinite(n)) {
        throw new Error(`Burst.Physics: World.set: ${name}: expected a finite number, got ${String(v)}`);
      }
      if (name === 'dt' && !(n > 0 && n <= 0.05)) {
        throw new Error(`Burst.Physics: World.set: dt: expected a time step in (0, 0.05] s, got ${n}`);
      }
      heap.check(heap.raw.bw_world_set_param(this.handle, id, n), `World.set(${name})`);
    };
    if (o.gravity !== undefined) {
      if (!Array.isArray(o.gravity) || o.gravity.length !== 3) {
        throw new Error(`Burst.Physics: World.set: gravity: expected three numbers, got ${String(o.gravity)}`);
      }
      set(W.gravityX, o.gravity[0], 'gravity[0]');
      set(W.gravityY, o.gravity[1], 'gravity[1]');
      set(W.gravityZ, o.gravity[2], 'gravity[2]');
    }
    set(W.dt, o.dt, 'dt');
    set(W.groundY, o.groundY, 'groundY');
    set(W.groundEnabled, o.ground, 'ground');
    set(W.friction, o.friction, 'friction');
    set(W.footStiffness, o.foot?.stiffness, 'foot.stiffness');
    set(W.footDamping, o.foot?.damping, 'foot.damping');
    set(W.footSpinDamping, o.foot?.spinDamping, 'foot.spinDamping');
    set(W.footSpinRadius, o.foot?.spinRadius, 'foot.spinRadius');
    set(W.bodyStiffness, o.body?.stiffness, 'body.stiffness');
    set(W.bodyDamping, o.body?.damping, 'body.damping');
    set(W.characterStiffness, o.character?.stiffness, 'character.stiffness');
    set(W.characterDamping, o.character?.damping, 'character.damping');
    set(W.characterFriction, o.character?.friction, 'character.friction');
    set(W.tangentRatio, o.tangentRatio, 'tangentRatio');
    set(W.momentumProjection, o.momentumProjection, 'momentumProjection');
    if (o.contactMass !== undefined && o.contactMass !== 'foot' && o.contactMass !== 'articulated') {
      throw new Error(`Burst.Physics: World.set: contactMass: expected 'foot' or 'articulated', got ${String(o.contactMass)}`);
    }
    set(W.contactMass, o.contactMass === undefined ? undefined : o.contactMass === 'articulated' ? 1 : 0, 'contactMass');
    set(W.maxLinearSpeed, o.maxLinearSpeed, 'maxLinearSpeed');
    set(W.maxAngularSpeed, o.maxAngularSpeed, 'maxAngularSpeed');
    set(W.recordContacts, o.recordContacts, 'recordContacts');
  }

  /** Reads one world parameter by id (constants.ts W). */
  param(id: number): number {
    return this.#live('param').raw.bw_world_get_param(this.handle, id);
  }

  get dt(): number {
    return this.param(W.dt);
  }
  /** Simulated seconds since creation (or as restored by a snapshot). */
  get time(): number {
    return this.param(W.time);
  }
  get friction(): number {
    return this.param(W.friction);
  }

  get characters(): readonly Character[] {
    return this.#characters;
  }

  /** Builds a character in its rest pose at the origin; set its state before stepping. */
  addCharacter(def: CharacterDefinition, options: AddCharacterOptions = {}): Character {
    const heap = this.#live('addCharacter');
    const encoded = encodeDefinition(def, options.supportBodies ?? SUPPORT_BODIES);
    const p = heap.reserve(encoded.length);
    heap.f64().set(encoded, p / 8);
    const h = heap.raw.bw_character_create(this.handle, p, def.bodies.length);
    if (!h) throw new Error(`Burst.Physics: addCharacter: ${heap.lastError()}`);
    const c = new Character(this.#host, h, def.bodies.length);
    this.#characters.push(c);
    try {
      c.set(options);
    } catch (e) {
      c.free();
      throw e;
    }
    return c;
  }

  /**
   * Advances `substeps` fixed steps (dt each). Contacts of these substeps are then in `contacts`.
   * A divergence (NaN, or a speed past the bounds) stops the step and is reported here; the
   * world's state then reads as an error until restore() (or setState of its characters).
   */
  step(substeps = 1): StepResult {
    const heap = this.#live('step');
    if (!(Number.isInteger(substeps) && substeps >= 0 && substeps <= 1_000_000)) {
      throw new Error(`Burst.Physics: World.step: substeps: expected an integer 0 to 1000000, got ${substeps}`);
    }
    const r = heap.raw.bw_world_step(this.handle, substeps);
    if (r === BW_DIVERGED) {
      return { ok: false, diverged: true, substeps: 0, message: `Burst.Physics: World.step: ${heap.lastError()}` };
    }
    heap.check(r, 'World.step');
    return { ok: true, substeps: r };
  }

  /** Number of contact records from the last step call. */
  get contactCount(): number {
    return this.#live('contactCount').raw.bw_world_contact_count(this.handle);
  }

  /**
   * The contact records of the last step call (CONTACT_STRIDE doubles each, layout in
   * constants.ts), as a view into wasm memory: valid until the next call into the module.
   */
  get contacts(): Float64Array {
    const heap = this.#live('contacts');
    const n = heap.raw.bw_world_contact_count(this.handle);
    const p = heap.raw.bw_world_contacts(this.handle);
    return heap.f64().subarray(p / 8, p / 8 + n * CONTACT_STRIDE);
  }

  /** Doubles in a snapshot of this world (depends on its characters). */
  get snapshotSize(): number {
    const heap = this.#live('snapshotSize');
    return heap.check(heap.raw.bw_world_snapshot_size(this.handle), 'World.snapshotSize');
  }

  /**
   * Copies the world's dynamic state (time, every body's position and velocity, friction anchors,
   * pending loads) into `out` (or a new array), bit-exact. Not included: options, gains, targets.
   */
  snapshot(out?: Float64Array): Float64Array {
    const heap = this.#live('snapshot');
    const n = this.snapshotSize;
    const dst = out ?? new Float64Array(n);
    if (dst.length < n) throw new Error(`Burst.Physics: World.snapshot: out holds ${dst.length} doubles, need ${n}`);
    const p = heap.reserve(n);
    heap.check(heap.raw.bw_world_snapshot(this.handle, p), 'World.snapshot');
    dst.set(heap.f64().subarray(p / 8, p / 8 + n));
    return dst;
  }

  /** Restores a snapshot of this world (same characters); clears a divergence. */
  restore(snapshot: Float64Array): void {
    const heap = this.#live('restore');
    const n = this.snapshotSize;
    if (snapshot.length < n) {
      throw new Error(`Burst.Physics: World.restore: the snapshot holds ${snapshot.length} doubles, this world needs ${n}`);
    }
    const p = heap.reserve(n);
    heap.f64().set(snapshot.subarray(0, n), p / 8);
    heap.check(heap.raw.bw_world_restore(this.handle, p), 'World.restore');
  }

  get freed(): boolean {
    return this.#freed;
  }

  /** Destroys the world and its characters in the module. MUST be called; idempotent. */
  free(): void {
    if (this.#freed) return;
    for (const c of this.#characters) c.markFreed();
    this.#characters = [];
    this.#freed = true;
    this.#heap.raw.bw_world_destroy(this.handle);
  }
}
