/**
 * Node-only library files: read, write, list a directory, load the shipped library. Uses node:fs,
 * so browser code must import shipped.ts / library-file.ts instead.
 *
 * A library directory holds one or more .burstlib files (library-file.ts); loading a directory
 * reads every such file in name order and merges their clips (names must be unique across files).
 */
import { existsSync, readdirSync, readFileSync, writeFileSync, mkdirSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import type { MotionLibrary } from './clip.ts';
import { LIBRARY_EXTENSION, mergeLibraries, parseLibrary, serializeLibrary, type SerializeOptions } from './library-file.ts';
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

/** Serialises `lib` and writes it to `path` (creating its directory). */
export function writeLibraryFile(path: string, lib: MotionLibrary, options: SerializeOptions = {}): void {
  mkdirSync(dirname(resolve(path)), { recursive: true });
  writeFileSync(path, serializeLibrary(lib, options));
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

/** Reads every .burstlib file of a directory and merges them. Throws if there are none. */
export function readLibraryDir(dir: string): MotionLibrary {
  const files = listLibraryFiles(dir);
  if (files.length === 0) throw new Error(`Burst.Library: ${dir}: no ${LIBRARY_EXTENSION} files`);
  return mergeLibraries(files.map(readLibraryFile));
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
