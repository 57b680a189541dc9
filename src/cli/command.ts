import { accessSync, constants, renameSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { dirname, resolve } from 'node:path';

/**
 * One `burst` subcommand. src/cli/main.ts lists them; each lives in src/cli/commands/NAME.ts and
 * default-exports a Command.
 */
export interface Command {
  name: string;
  /** One line for `burst --help`. */
  summary: string;
  /** Full usage text for `burst NAME --help`. */
  usage: string;
  /**
   * Runs the command with the arguments after its name. Resolves to the exit code. Throws a
   * CliError (or any Error with a clear message) for bad arguments; main.ts prints it and exits 2.
   */
  run(args: string[]): Promise<number>;
}

export class CliError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'CliError';
  }
}

/**
 * Parses `--flag value` and `--flag=value` and bare `--switch` arguments against a list of known
 * flags. Unknown flags throw a CliError that names them. Positional arguments are returned in order.
 */
export function parseArgs(
  args: string[],
  spec: Record<string, 'string' | 'boolean'>,
): { flags: Record<string, string | boolean>; positional: string[] } {
  const flags: Record<string, string | boolean> = {};
  const positional: string[] = [];
  for (let i = 0; i < args.length; i++) {
    const a = args[i]!;
    if (!a.startsWith('--')) {
      positional.push(a);
      continue;
    }
    const eq = a.indexOf('=');
    const name = eq >= 0 ? a.slice(2, eq) : a.slice(2);
    const kind = spec[name];
    if (kind === undefined) throw new CliError(`unknown flag --${shownArg(name)}`);
    if (kind === 'boolean') {
      if (eq >= 0) throw new CliError(`flag --${name} takes no value`);
      flags[name] = true;
    } else {
      let value: string | undefined;
      if (eq >= 0) value = a.slice(eq + 1);
      else value = args[++i];
      if (value === undefined) throw new CliError(`flag --${name} needs a value`);
      flags[name] = value;
    }
  }
  return { flags, positional };
}

const DECIMAL = /^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/;

/**
 * Parses a decimal number as written on a command line: an optional sign, digits with an optional
 * point, an optional exponent (`-45`, `0.15`, `.5`, `1e3`). NaN for anything else: the empty
 * string, spaces, hexadecimal, binary or octal (`0x10`), `Infinity`, digit separators, and values
 * that overflow to infinity.
 */
export function parseDecimal(text: string): number {
  if (!DECIMAL.test(text)) return NaN;
  const n = Number(text);
  return Number.isFinite(n) ? n : NaN;
}

/** Caps echoed command-line text (a 100 KB argument must not make a 100 KB message). */
export const shownArg = (v: string) => (v.length <= 200 ? v : `${v.slice(0, 200)}... (${v.length} characters)`);

/**
 * Reads a number flag, a decimal number (parseDecimal), or throws a CliError naming the flag and
 * the value: `--delay '' ` or `--facing 0x10` are refused, never read as 0 or 16.
 */
export function numberFlag(flags: Record<string, string | boolean>, name: string, fallback: number): number {
  const v = flags[name];
  if (v === undefined) return fallback;
  const n = typeof v === 'string' ? parseDecimal(v) : NaN;
  if (!Number.isFinite(n)) throw new CliError(`--${name}: expected a number, got "${shownArg(String(v))}" (a decimal number such as 0.15, -45 or 1e3)`);
  return n;
}

const codeOf = (e: unknown) => (e as NodeJS.ErrnoException).code ?? (e as Error).message;

/**
 * Refuses an output file before anything is computed: the empty path, an existing directory, or a
 * path whose directory is missing, is not a directory or is not writable. Throws a CliError naming
 * `flag` and the path.
 */
export function checkOutFile(path: string, flag = '--out'): void {
  if (path === '') throw new CliError(`${flag}: expected a file, got an empty path`);
  const full = resolve(path);
  try {
    if (statSync(full).isDirectory()) throw new CliError(`${flag}: ${shownArg(path)} is a directory, not a file`);
  } catch (e) {
    if (e instanceof CliError) throw e;
    // A missing file is the usual case; a missing or non-directory parent is named below.
    const code = (e as NodeJS.ErrnoException).code;
    if (code !== 'ENOENT' && code !== 'ENOTDIR') throw new CliError(`${flag}: ${shownArg(path)}: ${codeOf(e)}`);
  }
  const dir = dirname(full);
  let st;
  try {
    st = statSync(dir);
  } catch (e) {
    throw new CliError(`${flag}: ${shownArg(path)}: its directory ${shownArg(dir)} ${(e as NodeJS.ErrnoException).code === 'ENOENT' ? 'does not exist' : `cannot be read (${codeOf(e)})`}`);
  }
  if (!st.isDirectory()) throw new CliError(`${flag}: ${shownArg(path)}: ${shownArg(dir)} is not a directory`);
  try {
    accessSync(dir, constants.W_OK);
  } catch (e) {
    throw new CliError(`${flag}: ${shownArg(path)}: its directory ${shownArg(dir)} is not writable (${codeOf(e)})`);
  }
}

/** The file operations writeFileAtomic uses (a test may pass failing ones). */
export interface AtomicWriteIo {
  writeFileSync(path: string, data: string | Uint8Array): void;
  renameSync(from: string, to: string): void;
  rmSync(path: string, options: { force: true }): void;
}
const NODE_IO: AtomicWriteIo = { writeFileSync, renameSync, rmSync };

/**
 * Writes `data` to `path` atomically: into `PATH.tmp-PID` in the same directory, then renamed over
 * `path`, so `path` holds the old contents or the new, never a part (a full disk leaves the old
 * file). On failure the temporary file is removed and the error names `path`:
 * `PATH: cannot write (ENOSPC)`.
 */
export function writeFileAtomic(path: string, data: string | Uint8Array, io: AtomicWriteIo = NODE_IO): void {
  const tmp = `${path}.tmp-${process.pid}`;
  try {
    io.writeFileSync(tmp, data);
    io.renameSync(tmp, path);
  } catch (e) {
    try {
      io.rmSync(tmp, { force: true });
    } catch {
      // The write's own error is the one to report.
    }
    throw new Error(`${shownArg(path)}: cannot write (${codeOf(e)})`);
  }
}
