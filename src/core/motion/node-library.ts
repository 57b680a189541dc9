/**
 * Node-only library files: read, write, list a directory, load the shipped library. Uses node:fs,
 * so browser code must import shipped.ts / library-file.ts instead.
 *
 * A library directory holds one or more .burstlib files (library-file.ts); loading a directory
 * reads every such file in name order and merges their clips. A file that cannot be read, or whose
 * clip names repeat an earlier file's, is skipped and named (readLibraryDir's onSkip), so that one
 * bad file never makes the whole folder unreadable.
 */
import { existsSync, mkdirSync, readdirSync, readFileSync, renameSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { echo } from '../echo.ts';
import type { Clip, MotionLibrary } from './clip.ts';
import { LIBRARY_EXTENSION, parseLibrary, serializeLibrary, type SerializeOptions } from './library-file.ts';
import { SHIPPED_LIBRARY_FILE } from './shipped.ts';

/** Reads and parses one .burstlib file. */
export function readLibraryFile(path: string): MotionLibrary {
  let bytes: Uint8Array;
  try {
    bytes = readFileSync(path);
  } catch (e) {
    throw new Error(`Burst.Library: ${path}: cannot read (${(e as NodeJS.ErrnoException).code ?? (e as Error).message})`);
  }
  return parseLibrary(bytes, { file: path });
}

const codeOf = (e: unknown) => (e as NodeJS.ErrnoException).code ?? (e as Error).message;

/**
 * Creates directory `dir` and its missing parents, one level at a time from the nearest existing
 * ancestor (Node 20's recursive mkdirSync never returns for some targets, such as /proc/x). Throws
 * `Burst.Library: DIR: ...` naming the directory that cannot be made, or an existing non-directory.
 */
export function makeDirectory(dir: string): void {
  if (dir === '') throw new Error('Burst.Library: expected a directory, got an empty path');
  const missing: string[] = [];
  let d = resolve(dir);
  for (;;) {
    let isDir: boolean | null = null;
    try {
      isDir = statSync(d).isDirectory();
    } catch (e) {
      if ((e as NodeJS.ErrnoException).code !== 'ENOENT') throw new Error(`Burst.Library: ${d}: cannot use as a directory (${codeOf(e)})`);
    }
    if (isDir === true) break;
    if (isDir === false) throw new Error(`Burst.Library: ${d}: exists and is not a directory`);
    missing.push(d);
    const up = dirname(d);
    if (up === d) break;
    d = up;
  }
  for (let k = missing.length - 1; k >= 0; k--) {
    try {
      mkdirSync(missing[k]!);
    } catch (e) {
      if ((e as NodeJS.ErrnoException).code !== 'EEXIST') throw new Error(`Burst.Library: ${missing[k]}: cannot create the directory (${codeOf(e)})`);
    }
  }
}

/**
 * Serialises `lib` and writes it to `path` (creating its directory) atomically: into
 * `PATH.tmp-PID`, then renamed over `path`, so a reader sees the old file or the new one, never a
 * part. On failure the temporary file is removed and the error names `path`:
 * `Burst.Library: PATH: cannot write (ENOSPC)`. serializeLibrary's refusals come first, before any file is touched.
 */
export function writeLibraryFile(path: string, lib: MotionLibrary, options: SerializeOptions = {}): void {
  const bytes = serializeLibrary(lib, options);
  makeDirectory(dirname(resolve(path)));
  const tmp = `${path}.tmp-${process.pid}`;
  try {
    writeFileSync(tmp, bytes);
    renameSync(tmp, path);
  } catch (e) {
    rmSync(tmp, { force: true });
    throw new Error(`Burst.Library: ${path}: cannot write (${codeOf(e)})`);
  }
}

/** The .burstlib files of a directory, full paths, in name order. */
export function listLibraryFiles(dir: string): string[] {
  let names: string[];
  try {
    names = readdirSync(dir);
  } catch (e) {
    throw new Error(`Burst.Library: ${dir}: cannot list (${(e as NodeJS.ErrnoException).code ?? (e as Error).message})`);
  }
  return names.filter((n) => n.endsWith(LIBRARY_EXTENSION)).sort().map((n) => join(dir, n));
}

export interface ReadDirOptions {
  /**
   * Called for each file that is skipped, with its path and why (the reader's error message).
   * Default: console.warn(`Burst.Library: skipped FILE: MESSAGE`).
   */
  onSkip?: (file: string, message: string) => void;
}

/**
 * Reads every .burstlib file of a directory, in name order, and merges their clips. A file that
 * fails to read, or that holds a clip name an earlier file holds, is skipped and passed to
 * `onSkip`; the rest load. Throws when the directory holds no such file, or none that reads.
 */
export function readLibraryDir(dir: string, options: ReadDirOptions = {}): MotionLibrary {
  const files = listLibraryFiles(dir);
  if (files.length === 0) throw new Error(`Burst.Library: ${dir}: no ${LIBRARY_EXTENSION} files`);
  const onSkip = options.onSkip ?? ((file: string, message: string) => console.warn(`Burst.Library: skipped ${file}: ${message}`));
  const clips: Clip[] = [];
  const owner = new Map<string, string>();
  const skipped: string[] = [];
  for (const file of files) {
    let lib: MotionLibrary;
    try {
      lib = readLibraryFile(file);
    } catch (e) {
      skipped.push(file);
      onSkip(file, (e as Error).message);
      continue;
    }
    const clash = lib.clips.find((c) => owner.has(c.name));
    if (clash) {
      skipped.push(file);
      onSkip(file, `Burst.Library: ${file}: clip "${echo(clash.name)}" is already in ${owner.get(clash.name)}`);
      continue;
    }
    for (const c of lib.clips) {
      owner.set(c.name, file);
      clips.push(c);
    }
  }
  if (clips.length === 0) throw new Error(`Burst.Library: ${dir}: no readable ${LIBRARY_EXTENSION} file (skipped ${skipped.join(', ')})`);
  return { clips };
}

/**
 * Absolute path of the shipped library file: public/motions/deepmimic.burstlib, found by walking up
 * from this module (works from src/ and from a bundle under dist/).
 */
export function shippedLibraryPath(): string {
  let dir = dirname(fileURLToPath(import.meta.url));
  for (let i = 0; i < 6; i++) {
    const p = join(dir, 'public', 'motions', SHIPPED_LIBRARY_FILE);
    if (existsSync(p)) return p;
    dir = dirname(dir);
  }
  throw new Error(`Burst.Library: cannot find public/motions/${SHIPPED_LIBRARY_FILE} above ${dirname(fileURLToPath(import.meta.url))}`);
}

/** Loads the shipped library (DeepMimic clips, each also mirrored) with body transforms by FK. */
export async function loadShippedLibrary(): Promise<MotionLibrary> {
  return readLibraryFile(shippedLibraryPath());
}
