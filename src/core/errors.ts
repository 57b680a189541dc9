/**
 * BurstError: every error Burst throws has a message that starts with its place, "Burst.AREA: "
 * (STYLE.md); a BurstError also states that place as `code`, e.g. "Burst.Respond", for a program
 * to test (`e instanceof BurstError && e.code === 'Burst.Respond'`) instead of reading the text.
 * The message stays as it is.
 */

/** The places Burst's errors name; other "Burst.X" codes may appear. */
export type BurstErrorCode =
  | 'Burst.Respond' | 'Burst.Responder' | 'Burst.Library' | 'Burst.Search' | 'Burst.BVH' | 'Burst.Physics'
  | 'Burst.PhysicsWorker' | 'Burst.Clip' | 'Burst.Three' | 'Burst.DeepMimic' | 'Burst.FK' | 'Burst.Quality'
  | (`Burst.${string}` & {});

const CODE_RE = /^(Burst\.[A-Za-z]+)(?::|$)/;

export class BurstError extends Error {
  readonly code: BurstErrorCode;

  constructor(message: string, options?: { cause?: unknown }) {
    super(message, options);
    this.name = 'BurstError';
    this.code = (CODE_RE.exec(message)?.[1] ?? 'Burst.Error') as BurstErrorCode;
  }
}

/**
 * The same error as a BurstError (changed in place: its message and stack stay) when it is an
 * Error whose message names a Burst place (its name stays too, so String(e) reads as before);
 * anything else unchanged.
 */
export function asBurstError<T>(e: T): T | BurstError {
  if (e instanceof BurstError || !(e instanceof Error)) return e;
  const m = CODE_RE.exec(e.message);
  if (!m) return e;
  Object.setPrototypeOf(e, BurstError.prototype);
  Object.defineProperty(e, 'code', { value: m[1], enumerable: true });
  return e;
}
