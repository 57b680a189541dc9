/**
 * The page's record of the Web Workers it starts (the responder's physics and search workers, the
 * render and import workers), for diagnostics and for the browser tests' crash hook.
 *
 * trackWorkers() must run before any worker is created: it replaces the global Worker constructor
 * with a subclass that records each instance and its script URL. crashWorker() then delivers an
 * error event to a recorded worker's owner, exactly as the browser does when a worker's script
 * throws, so the owner's recovery runs (it terminates that worker and starts a new one).
 */
interface Entry {
  url: string;
  worker: Worker;
}

const entries: Entry[] = [];
let installed = false;

export function trackWorkers(): void {
  if (installed || typeof Worker !== 'function') return;
  installed = true;
  const Native = Worker;
  class TrackedWorker extends Native {
    constructor(url: string | URL, options?: WorkerOptions) {
      super(url, options);
      entries.push({ url: String(url), worker: this });
    }
  }
  (globalThis as { Worker: typeof Worker }).Worker = TrackedWorker;
}

/** Script URLs of the workers started so far, oldest first. */
export function workerUrls(): string[] {
  return entries.map((e) => e.url);
}

/**
 * Reports a crash of the newest worker whose script URL contains `match` (e.g. "physics",
 * "search") to its owner. Returns false if there is none.
 */
export function crashWorker(match: string): boolean {
  for (let i = entries.length - 1; i >= 0; i--) {
    const e = entries[i]!;
    if (!e.url.includes(match)) continue;
    e.worker.dispatchEvent(new ErrorEvent('error', { message: `Burst.App: ${match} worker crash requested (test hook)` }));
    return true;
  }
  return false;
}
