/**
 * The in-process services: the physics module and the search in the calling thread (Node tests,
 * the CLI, or inside the page's workers themselves).
 */
import { POSE_STRIDE } from '../character/layout.ts';
import { HUMANOID } from '../character/humanoid.ts';
import type { CharacterDefinition } from '../character/types.ts';
import type { MotionLibrary } from '../motion/clip.ts';
import { loadPhysics, type Physics, type PhysicsSource } from '../physics/index.ts';
import type { World } from '../physics/world.ts';
import { buildSearchDatabase, type DatabaseOptions, type SearchDatabase } from '../search/database.ts';
import type { SearchOptions, SearchQuery } from '../search/query.ts';
import { MotionSearcher, type SearchResult } from '../search/search.ts';
import { runHead, runPassFrom, type PassHead } from './pass-head.ts';
import { runPass, SIM_DT, type PassRecord, type PassSpec } from './passes.ts';
import type { HeadRef, PhysicsService, SearchService } from './options.ts';
import { Responder, type ResponderConfig, type ResponderServices } from './responder.ts';

/** Runs passes on one world of one physics module. free() MUST be called. */
/**
 * The contact between the two characters in both passes, per point (N/m, N s/m): four times the
 * physics' default stiffness, so a blow presses the bodies into each other less deeply.
 */
export const CHARACTER_CONTACT = { stiffness: 2e5, damping: 600 };

/**
 * The feet's ground contact in both passes: integrated against the foot's own mass (the world's
 * default), not the character's through its joints (WorldOptions.contactMass 'articulated', which
 * a game's 2-4 ms steps need). Measured side by side on the quality grid of 96 at the passes' 0.5 ms
 * step, 'articulated' failed more of every rule (foot skate 6 -> 8, floating 19 -> 27, strength
 * 9 -> 12, delay 6 -> 7, friction 32 -> 34; the reactions grid's backward falls from behind 6 -> 5).
 */
export const FOOT_CONTACT_MASS = 'foot' as const;

/** Pass heads a LocalPhysics keeps (the newest; a response asks for one and resumes it within its burst). */
export const KEPT_HEADS = 8;

export class LocalPhysics implements PhysicsService {
  readonly physics: Physics;
  readonly character: CharacterDefinition;
  #world: World | null;
  readonly #heads = new Map<number, PassHead>();
  #nextHead = 1;

  constructor(physics: Physics, character: CharacterDefinition) {
    this.physics = physics;
    this.character = character;
    this.#world = physics.createWorld({ dt: SIM_DT, character: CHARACTER_CONTACT, contactMass: FOOT_CONTACT_MASS });
  }

  static async load(character: CharacterDefinition, source?: PhysicsSource): Promise<LocalPhysics> {
    return new LocalPhysics(await loadPhysics(source), character);
  }

  /** Runs one pass synchronously, from a kept head where it fits (pass-head.ts), else whole. */
  runSync(spec: PassSpec, from?: HeadRef | null): PassRecord {
    if (!this.#world) throw new Error('Burst.Respond: LocalPhysics.run: used after free()');
    const head = from ? this.#heads.get(from.id) ?? null : null;
    return head ? runPassFrom(this.#world, this.character, spec, head) : runPass(this.#world, this.character, spec);
  }

  run(spec: PassSpec, from?: HeadRef | null): Promise<PassRecord> {
    try {
      return Promise.resolve(this.runSync(spec, from));
    } catch (e) {
      return Promise.reject(e);
    }
  }

  /** Runs and keeps a pass's first `ticks` control ticks, synchronously (PhysicsService.head). */
  headSync(spec: PassSpec, ticks: number): HeadRef {
    if (!this.#world) throw new Error('Burst.Respond: LocalPhysics.head: used after free()');
    const head = runHead(this.#world, this.character, spec, ticks);
    const id = this.#nextHead++;
    this.#heads.set(id, head);
    for (const old of this.#heads.keys()) {
      if (this.#heads.size <= KEPT_HEADS) break;
      this.#heads.delete(old);
    }
    return { id, steps: { ...head.rec.steps }, recipientPoses: head.rec.recipientPoses.slice(0, head.recorded * POSE_STRIDE) };
  }

  head(spec: PassSpec, ticks: number): Promise<HeadRef> {
    try {
      return Promise.resolve(this.headSync(spec, ticks));
    } catch (e) {
      return Promise.reject(e);
    }
  }

  free(): void {
    this.#world?.free();
    this.#world = null;
    this.#heads.clear();
  }
}

/** The search over one library, in-process. */
export class LocalSearch implements SearchService {
  #searcher: MotionSearcher;

  constructor(library: MotionLibrary, character: CharacterDefinition, options: Partial<DatabaseOptions> = {}) {
    this.#searcher = new MotionSearcher(buildSearchDatabase(library, character, options));
  }

  get database(): SearchDatabase {
    return this.#searcher.db;
  }

  querySync(q: SearchQuery, options?: Partial<SearchOptions>): SearchResult {
    return this.#searcher.search(q, options);
  }

  query(q: SearchQuery, options?: Partial<SearchOptions>): Promise<SearchResult> {
    try {
      return Promise.resolve(this.querySync(q, options));
    } catch (e) {
      return Promise.reject(e);
    }
  }
}

/**
 * A responder whose physics and search run in the calling thread (Node: tests, the CLI, tools).
 * free() MUST be called.
 */
export function createLocalResponder(config: ResponderConfig & { physicsSource?: PhysicsSource; database?: Partial<DatabaseOptions> }): Responder {
  const character = config.character ?? HUMANOID;
  const services = (async (): Promise<ResponderServices> => {
    const physics = await LocalPhysics.load(character, config.physicsSource);
    const db = config.database ?? {};
    let search = new LocalSearch(config.library, character, db);
    const service = {
      query: (q: SearchQuery, o?: Partial<SearchOptions>) => search.query(q, o),
      setLibrary: async (lib: MotionLibrary) => {
        search = new LocalSearch(lib, character, db);
      },
    };
    return {
      physics,
      search: service,
      searchOver: async (lib: MotionLibrary) => Object.assign(new LocalSearch(lib, character, db), { free: () => undefined }),
      searchWindowFrames: search.database.windowFrames,
      searchRate: search.database.rate,
      free: () => physics.free(),
    };
  })();
  return new Responder({ ...config, character }, services);
}
