/**
 * The responder: Burst's main entry for games and tools. It owns the physics and search services
 * and turns scenarios into responses (pipeline.ts).
 */
import { HUMANOID } from '../character/humanoid.ts';
import type { CharacterDefinition } from '../character/types.ts';
import type { Clip, MotionLibrary } from '../motion/clip.ts';
import { DEFAULT_DATABASE_OPTIONS } from '../search/database.ts';
import { computeImpulseResponse } from './impulse.ts';
import { computeResponse, type PhysicsService, type ResponseOptions, type SearchService } from './pipeline.ts';
import type { ImpulseScenario, ResponseResult, Scenario } from './types.ts';
import { validateResponseOptions } from './validate-options.ts';
import { warmUpScenario, warmUpStrikes } from './warm.ts';
import { filterLibrary, type MatchFilter } from './clip-filter.ts';
import { asBurstError } from '../errors.ts';
import { checkPlacement, placeResult } from './world.ts';
import { placePose, type Placement } from './placement.ts';
import { POSE_STRIDE } from '../character/layout.ts';
import { FrameStream, type FramesListener } from './stream.ts';

const E = 'Burst.Respond';

/** Per-call options of respond and respondToImpulse: a clip filter (clip-filter.ts), an AbortSignal, a frames listener. */
export interface RespondOptions extends MatchFilter {
  signal?: AbortSignal;
  /**
   * Hears the response's frames as they become final (stream.ts), so that a game can start
   * playing before the result is done: a strike's frames before the impact (all but the last
   * GROUND_TENT, 8) as soon as the scene is placed, before simulation 1; the rest when the response
   * is done, just before the call's Promise resolves (chunk.last). A game's own hit
   * (respondToImpulse) starts at the impact: one delivery, the whole response. The chunks
   * concatenated are the result's tracks bit for bit. Nothing is delivered once `signal` is
   * aborted; an error thrown by the listener rejects the call.
   */
  onFrames?: FramesListener;
  /**
   * respond only: where Burst's scene frame (the attacker starting at the origin facing +Z) lies
   * in the game's world: turned by `yaw` about +Y (radians), then moved by (x, z) metres
   * (world.ts). Default: the scene frame is the world.
   */
  place?: { x: number; z: number; yaw: number };
  /**
   * True adds result.simulations, the recipient's poses in the first burst's simulation 1 (the
   * naive pass the search compares) and simulation 2 (the active pass), each with the result
   * frame it starts at (the impact; 0 for respondToImpulse) and placed by `place` like the
   * tracks; to show the paper's Figure 1 in a scene. The response itself is the same with or
   * without it.
   */
  simulations?: boolean;
}

const kindOf = (v: unknown) => (v === null ? 'null' : Array.isArray(v) ? 'an array' : typeof v === 'object' ? 'an object' : `${typeof v} ${String(v).slice(0, 40)}`);

/** Throws unless `lib` looks like a MotionLibrary: an object with a `clips` array of clip objects. */
function checkLibrary(where: string, lib: unknown): asserts lib is MotionLibrary {
  const clips = typeof lib === 'object' && lib !== null ? (lib as { clips?: unknown }).clips : undefined;
  if (!Array.isArray(clips)) throw new Error(`${E}: ${where}: expected a MotionLibrary ({ clips: Clip[] }), got ${kindOf(lib)}${lib && typeof lib === 'object' ? ' without a clips array' : ''}`);
  for (let i = 0; i < clips.length; i++) {
    const c = clips[i] as Partial<Clip> | null;
    if (typeof c !== 'object' || c === null || typeof c.name !== 'string' || !(c.poses instanceof Float32Array) || !(c.bodies instanceof Float32Array)) {
      throw new Error(`${E}: ${where}: clips[${i}]: expected a Clip (name, fps, frameCount, poses and bodies as Float32Arrays), got ${kindOf(c)}`);
    }
  }
}

function checkScenario(where: string, s: unknown, expected: string): void {
  if (typeof s !== 'object' || s === null || Array.isArray(s)) throw new Error(`${E}: ${where}: expected ${expected}, got ${kindOf(s)}`);
}

/** Whether the call asks for the simulations (RespondOptions.simulations); throws unless absent or a boolean. */
function simulationsOf(options: RespondOptions | undefined): boolean {
  const v = options?.simulations;
  if (v !== undefined && typeof v !== 'boolean') throw new Error(`${E}: simulations: expected true or false, got ${kindOf(v)}`);
  return v === true;
}

/** The result's simulation passes placed by `pl`, in place (placeResult moves the tracks, not these). */
function placeSimulations(r: ResponseResult, pl: Placement): void {
  if (!r.simulations) return;
  for (const { poses } of [r.simulations.sim1, r.simulations.sim2]) {
    for (let o = 0; o < poses.length; o += POSE_STRIDE) placePose(pl, poses, o);
  }
}

/** The call's frame stream, if it asked for one (RespondOptions.onFrames). */
function streamOf(options: RespondOptions | undefined): FrameStream | null {
  const f = options?.onFrames;
  if (f === undefined) return null;
  if (typeof f !== 'function') throw new Error(`${E}: onFrames: expected a function (chunk) => void, got ${kindOf(f)}`);
  return new FrameStream(f, options?.signal);
}

/** What a responder runs on: the physics and the search, in-process or in workers. */
export interface ResponderServices {
  physics: PhysicsService;
  search: SearchService & { setLibrary?(lib: MotionLibrary): Promise<void> };
  /** Search database window length (frames) and rate (Hz). */
  searchWindowFrames: number;
  searchRate: number;
  /** A search over another library (a per-call clip filter's clips); free() MUST be called on it. */
  searchOver?(library: MotionLibrary): Promise<SearchService & { free(): void }>;
  /** Resolves once every service is really up (workers started, module loaded, database built); absent: already up. */
  warm?(): Promise<void>;
  /** Registers a listener for a worker that died (workers only). */
  onWorkerError?(listener: (message: string) => void): void;
  free(): void;
}

export interface ResponderConfig {
  /** The motion library to search and play (e.g. the shipped one, merged with your own). */
  library: MotionLibrary;
  /** The character; default HUMANOID. */
  character?: CharacterDefinition;
  /**
   * Tuning (pipeline.ts DEFAULT_RESPONSE_OPTIONS); checked against the ranges of
   * validate-options.ts when the responder is created (a value out of range throws).
   */
  options?: Partial<ResponseOptions>;
}

export class Responder {
  #library: MotionLibrary;
  readonly character: CharacterDefinition;
  readonly options: Partial<ResponseOptions>;
  #services: Promise<ResponderServices>;
  #queue: Promise<unknown> = Promise.resolve();
  #freed = false;
  #warm: Promise<void> | null = null;
  /** Searches over filtered libraries, by filterLibrary's key, the latest used last (at most FILTERED_KEPT). */
  #filtered = new Map<string, Promise<SearchService & { free(): void }>>();

  /** Internal: use createResponder (src/index.ts) or createLocalResponder (Node). */
  constructor(config: ResponderConfig, services: Promise<ResponderServices>) {
    try {
      if (typeof config !== 'object' || config === null) throw new Error(`${E}: expected a ResponderConfig ({ library, character?, options? }), got ${kindOf(config)}`);
      checkLibrary('library', config.library);
      validateResponseOptions(config.options);
    } catch (e) {
      // The services are already starting: release them, as no one else can.
      void services.then((s) => s.free(), () => undefined);
      throw asBurstError(e);
    }
    this.#library = config.library;
    this.character = config.character ?? HUMANOID;
    this.options = config.options ?? {};
    this.#services = services;
  }

  get library(): MotionLibrary {
    return this.#library;
  }

  /** Calls `listener` with a message whenever a worker dies (it is replaced on the next request). */
  onWorkerError(listener: (message: string) => void): void {
    void this.#services.then((s) => s.onWorkerError?.(listener));
  }

  /**
   * Resolves once the physics module is loaded (in its worker, in a page), the search database
   * built, and three responses computed and thrown away (warm.ts: a small impulse and two strike
   * scenes that land): the first response after it costs about what later ones do.
   */
  ready(): Promise<void> {
    this.#warm ??= (async () => {
      const s = await this.#services;
      await s.warm?.();
      const scenario = warmUpScenario(this.#library, this.character);
      // Best effort: a library the warm-up cannot use still makes a responder that is ready.
      if (scenario) await this.respondToImpulse(scenario).catch(() => undefined);
      for (const strike of warmUpStrikes(this.#library)) await this.respond(strike).catch(() => undefined);
    })().catch((e: unknown) => {
      this.#warm = null; // a service that failed to start is tried again by the next call
      throw asBurstError(e);
    });
    return this.#warm;
  }

  // One response at a time: the services hold one world and one searcher each. Calls made while
  // one computes wait their turn, in the order they were made.
  #serial<T>(job: (s: ResponderServices) => Promise<T>, signal?: AbortSignal): Promise<T> {
    if (this.#freed) return Promise.reject(asBurstError(new Error('Burst.Responder: used after free()')));
    if (signal?.aborted) return Promise.reject(signal.reason);
    // Every error out of a response is a BurstError (errors.ts), its message unchanged.
    const run = this.#queue.then(async () => {
      signal?.throwIfAborted(); // aborted while waiting: its turn computes nothing
      return job(await this.#services);
    }).catch((e: unknown) => {
      throw asBurstError(e);
    });
    this.#queue = run.catch(() => undefined);
    if (!signal) return run;
    // Aborted while computing: the caller hears at once; the computation ends unseen (the calls
    // after it still wait for it, as the services are busy until then).
    return new Promise<T>((resolve, reject) => {
      const abort = () => reject(signal.reason);
      signal.addEventListener('abort', abort, { once: true });
      run.then(
        (v) => { signal.removeEventListener('abort', abort); resolve(v); },
        (e: unknown) => { signal.removeEventListener('abort', abort); reject(e); },
      );
    });
  }

  /** The search for a call: the responder's own, or one over the clips `filter` allows (built once, then kept). */
  async #searchFor(s: ResponderServices, filter: MatchFilter | undefined): Promise<SearchService> {
    const sub = filterLibrary(this.#library, filter);
    if (sub === null) return s.search;
    if (!s.searchOver) throw new Error(`${E}: clips: this responder's search cannot be restricted`);
    let found = this.#filtered.get(sub.key);
    if (found) this.#filtered.delete(sub.key);
    else found = s.searchOver(sub.library);
    this.#filtered.set(sub.key, found);
    found.catch(() => this.#filtered.get(sub.key) === found && this.#filtered.delete(sub.key));
    while (this.#filtered.size > FILTERED_KEPT) {
      const [oldest, old] = this.#filtered.entries().next().value!;
      this.#filtered.delete(oldest);
      void old.then((o) => o.free(), () => undefined);
    }
    return found;
  }

  #dropFiltered(): void {
    for (const f of this.#filtered.values()) void f.then((o) => o.free(), () => undefined);
    this.#filtered.clear();
  }

  /**
   * Computes the response to a strike between two mocap characters. `options` restricts the clips
   * the recipient may end in (clip-filter.ts: names or a test, and `mirrored: false`) and may carry
   * an AbortSignal: aborted, the call rejects with the signal's reason at once (while it waits its
   * turn, nothing is computed for it). `options.onFrames` hears the frames as they become final:
   * those before the impact before simulation 1 starts, the rest when the response is done.
   */
  respond(scenario: Scenario, options?: RespondOptions): Promise<ResponseResult> {
    const place = options?.place;
    let stream: FrameStream | null;
    let simulations: boolean;
    try {
      checkScenario('respond', scenario, 'a Scenario ({ attackerClip, recipientClip, facingDeg, ... })');
      if (place !== undefined) checkPlacement(place);
      stream = streamOf(options);
      simulations = simulationsOf(options);
    } catch (e) {
      return Promise.reject(asBurstError(e));
    }
    return this.#serial(async (s) => {
      const r = await computeResponse(
        { character: this.character, library: this.#library, physics: s.physics, search: await this.#searchFor(s, options), searchWindowFrames: s.searchWindowFrames, searchRate: s.searchRate, options: this.options },
        scenario,
        stream ? (frames) => stream.before(this.character, frames, place) : undefined,
        simulations ? { simulations } : undefined,
      );
      const placed = place ? placeResult(r, place) : r;
      if (place) placeSimulations(placed, place);
      stream?.finish(placed);
      return placed;
    }, options?.signal);
  }

  /**
   * A game's hit: the recipient's own state and an impulse on one body, with no attacker. `options`
   * as for respond; `onFrames` hears the whole response at once, or, with the responder's
   * options.impulseLead, the reaction delay's frames first, while the search runs (stream.ts).
   */
  respondToImpulse(scenario: ImpulseScenario, options?: RespondOptions): Promise<ResponseResult> {
    let stream: FrameStream | null;
    let simulations: boolean;
    try {
      checkScenario('respondToImpulse', scenario, 'an ImpulseScenario ({ pose, velocity, recipientClip, recipientTime, body, point, impulse })');
      stream = streamOf(options);
      simulations = simulationsOf(options);
    } catch (e) {
      return Promise.reject(asBurstError(e));
    }
    return this.#serial(async (s) => {
      const r = await computeImpulseResponse(
        { character: this.character, library: this.#library, physics: s.physics, search: await this.#searchFor(s, options), searchWindowFrames: s.searchWindowFrames, searchRate: s.searchRate, options: this.options },
        scenario,
        simulations ? { simulations } : undefined,
        stream ? (poses) => stream.lead(poses) : undefined,
      );
      stream?.finish(r);
      return r;
    }, options?.signal);
  }

  /** Replaces the library (the search database is rebuilt); the old one stays in use until it is ready. */
  setLibrary(library: MotionLibrary): Promise<void> {
    try {
      checkLibrary('setLibrary', library);
    } catch (e) {
      return Promise.reject(asBurstError(e));
    }
    return this.#serial(async (s) => {
      if (!s.search.setLibrary) throw new Error('Burst.Responder: this search service cannot change its library');
      await s.search.setLibrary(library);
      this.#library = library;
      this.#dropFiltered();
    });
  }

  /** Releases the physics module and the workers. MUST be called when done; idempotent. */
  free(): void {
    if (this.#freed) return;
    this.#freed = true;
    this.#dropFiltered();
    void this.#services.then((s) => s.free(), () => undefined);
  }
}

/** How many filtered searches a responder keeps (each holds a database of its clips; in a page, a worker). */
export const FILTERED_KEPT = 4;

export const DEFAULT_SEARCH_WINDOW = { frames: DEFAULT_DATABASE_OPTIONS.windowFrames, rate: DEFAULT_DATABASE_OPTIONS.rate };
