/**
 * The page's side of the responder: one lane of work handed to the workers, newest request first.
 *
 * - request() debounces control changes; only the newest pending scenario is kept, and a result
 *   that comes back after the controls moved on is dropped as stale (never shown).
 * - Library changes (setLibrary) go ahead of everything, then the current scenario is recomputed.
 * - Background jobs (the Figure 2 row) run only while nothing newer waits, start only after the
 *   controls have been still for BACKGROUND_IDLE_MS, and are abandoned when the controls change.
 * - A job that fails because a worker died is reported and retried once after the responder has
 *   restarted the worker.
 * The main thread only posts messages and receives results here; all the work is in the workers.
 */
import type { MotionLibrary } from '../core/motion/clip.ts';
import type { ImpulseScenario, ResponseResult, Scenario } from '../core/response/types.ts';

/** What the page needs of the library's responder (src/index.ts, createResponder). */
export interface PageResponder {
  respond(scenario: Scenario): Promise<ResponseResult>;
  /** A click's hit (click-hit.ts): an impulse on one body of the recipient, no attacker. */
  respondToImpulse(hit: ImpulseScenario): Promise<ResponseResult>;
  setLibrary(library: MotionLibrary): Promise<void>;
  free(): void;
}

/** Quiet time (ms) after the last request before background jobs may start. */
export const BACKGROUND_IDLE_MS = 1000;

export interface BackgroundJob {
  tag: string;
  scenario: Scenario;
}

type Job =
  /** `hit`: the job is a click's impulse (respondToImpulse) instead of the strike `scenario`. */
  | { kind: 'main'; gen: number; key: string; scenario: Scenario; hit?: ImpulseScenario; tries: number }
  | { kind: 'library'; library: MotionLibrary }
  | { kind: 'background'; gen: number; job: BackgroundJob };

export interface SessionEvents {
  /** A current result: `key` is the scenario key it answers, `ms` the wall time from request to result. */
  result(key: string, result: ResponseResult, ms: number): void;
  background(tag: string, result: ResponseResult): void;
  /** A failed job, with its message (a bad scenario, or a worker that died). */
  error(message: string, kind: Job['kind']): void;
}

export class ResponseSession {
  private gen = 0;
  private pendingMain: Extract<Job, { kind: 'main' }> | null = null;
  private pendingLibrary: MotionLibrary | null = null;
  private backgroundQueue: Extract<Job, { kind: 'background' }>[] = [];
  private running: Job | null = null;
  private timer: ReturnType<typeof setTimeout> | undefined;
  private requestedAt = 0;
  private debouncing = false;
  private lastRequest = 0;
  private idleTimer: ReturnType<typeof setTimeout> | undefined;
  /** Results shown, results dropped as stale, failures: for the page's test hook. */
  readonly counts = { requested: 0, started: 0, shown: 0, stale: 0, failed: 0, background: 0, workerDeaths: 0 };

  constructor(private readonly responder: PageResponder, private readonly events: SessionEvents) {}

  /**
   * Asks for the response to `scenario` after `debounceMs` without a newer request. Requests
   * coalesce: one computation is in flight at a time and one waits (the latest; a newer request
   * replaces it), so a slider drag computes what it can keep up with, and the value it ends on.
   */
  request(scenario: Scenario, key: string, debounceMs = 120, hit?: ImpulseScenario): void {
    this.counts.requested++;
    this.lastRequest = performance.now();
    this.backgroundQueue.length = 0;
    clearTimeout(this.timer);
    const running = this.running;
    if (running?.kind === 'main' && running.key === key && this.pendingLibrary === null) {
      // back to the scenario in flight (a drag that returned to where it was): its result is current again
      this.gen = running.gen;
      this.pendingMain = null;
      this.debouncing = false;
      return;
    }
    this.gen++;
    const job = { kind: 'main' as const, gen: this.gen, key, scenario, hit, tries: 0 };
    this.debouncing = true;
    const fire = (): void => {
      this.debouncing = false;
      this.requestedAt = performance.now();
      this.pendingMain = job;
      this.pump();
    };
    // while a computation runs this one waits anyway: queue it at once, replacing any older one
    if (debounceMs <= 0 || this.running) fire();
    else this.timer = setTimeout(fire, debounceMs);
  }

  /** Replaces the search's library, then recomputes `scenario`. */
  setLibrary(library: MotionLibrary, scenario: Scenario, key: string): void {
    this.pendingLibrary = library;
    this.request(scenario, key, 0);
  }

  /** Queues low-priority jobs tied to the current controls. */
  queueBackground(jobs: BackgroundJob[]): void {
    for (const job of jobs) this.backgroundQueue.push({ kind: 'background', gen: this.gen, job });
    this.pump();
  }

  /** Drops the background jobs not yet started. */
  clearBackground(): void {
    this.backgroundQueue.length = 0;
  }

  /** A main request (or a library change) is waiting, debouncing or computing; background work does not count. */
  get busy(): boolean {
    return this.debouncing || this.pendingMain !== null || this.pendingLibrary !== null ||
      (this.running !== null && this.running.kind !== 'background');
  }

  get backgroundPending(): number {
    return this.backgroundQueue.length + (this.running?.kind === 'background' ? 1 : 0);
  }

  private next(): Job | null {
    if (this.pendingLibrary) {
      const library = this.pendingLibrary;
      this.pendingLibrary = null;
      return { kind: 'library', library };
    }
    if (this.pendingMain) {
      const j = this.pendingMain;
      this.pendingMain = null;
      return j;
    }
    const quiet = performance.now() - this.lastRequest;
    if (this.backgroundQueue.length > 0 && quiet < BACKGROUND_IDLE_MS) {
      // come back when the controls have been still long enough
      clearTimeout(this.idleTimer);
      this.idleTimer = setTimeout(() => this.pump(), BACKGROUND_IDLE_MS - quiet + 1);
      return null;
    }
    while (this.backgroundQueue.length > 0) {
      const j = this.backgroundQueue.shift()!;
      if (j.gen === this.gen) return j;
    }
    return null;
  }

  private pump(): void {
    if (this.running) return;
    const job = this.next();
    if (!job) return;
    this.running = job;
    void this.run(job).finally(() => {
      this.running = null;
      this.pump();
    });
  }

  private async run(job: Job): Promise<void> {
    try {
      if (job.kind === 'library') {
        await this.responder.setLibrary(job.library);
      } else if (job.kind === 'main') {
        this.counts.started++;
        const result = job.hit ? await this.responder.respondToImpulse(job.hit) : await this.responder.respond(job.scenario);
        if (job.gen !== this.gen) {
          this.counts.stale++;
          return;
        }
        this.counts.shown++;
        this.events.result(job.key, result, performance.now() - this.requestedAt);
      } else {
        const result = await this.responder.respond(job.job.scenario);
        if (job.gen !== this.gen) return;
        this.counts.background++;
        this.events.background(job.job.tag, result);
      }
    } catch (err) {
      this.counts.failed++;
      const message = err instanceof Error ? err.message : String(err);
      this.events.error(message, job.kind);
      // A worker that died is restarted by the responder; try the current scenario once more.
      if (job.kind === 'main' && job.gen === this.gen && job.tries === 0 && /worker/i.test(message) && !this.pendingMain) {
        this.pendingMain = { ...job, tries: 1 };
      }
    }
  }

  free(): void {
    clearTimeout(this.timer);
    clearTimeout(this.idleTimer);
    this.backgroundQueue.length = 0;
    this.pendingMain = null;
    this.responder.free();
  }
}
