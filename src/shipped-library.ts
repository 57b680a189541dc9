/**
 * The shipped motion library (public/motions/deepmimic.burstlib: the DeepMimic clips, each also
 * mirrored) as a URL that bundlers understand, for pages and games that embed Burst:
 *
 *   import { fetchShippedLibrary } from 'burst/shipped-library';
 *   const library = await fetchShippedLibrary();
 *
 * A separate entry point on purpose: a bundler copies the 1 MB file into a build only when this
 * module is imported. It works in Node too (it reads the file inside the installed package);
 * 'burst/node' has loadShippedLibrary, which does the same.
 */
import type { MotionLibrary } from './core/motion/clip.ts';
import { parseLibrary } from './core/motion/library-file.ts';
import { fetchLibrary } from './core/motion/shipped.ts';

/**
 * Absolute URL of the shipped library file. In a bundled page it is the hashed asset the bundler
 * emitted; in Node, the file: URL inside the installed package (or the repository).
 */
export const SHIPPED_LIBRARY_ASSET_URL: string = new URL('../public/motions/deepmimic.burstlib', import.meta.url).href;

/**
 * Loads and parses the shipped library: fetched over HTTP in a page or worker, read from disk when
 * the URL is a file: URL (Node's fetch does not read those). Throws `Burst.Library: URL: ...`.
 */
export async function fetchShippedLibrary(): Promise<MotionLibrary> {
  const url = SHIPPED_LIBRARY_ASSET_URL;
  if (!url.startsWith('file:')) return fetchLibrary(url);
  // Not a literal, so that a page's bundler does not try to resolve it.
  const fsModule = 'node:fs/promises';
  const { readFile } = (await import(/* @vite-ignore */ fsModule)) as typeof import('node:fs/promises');
  let bytes: Uint8Array;
  try {
    bytes = await readFile(new URL(url));
  } catch (e) {
    throw new Error(`Burst.Library: ${url}: cannot read (${(e as NodeJS.ErrnoException).code ?? (e as Error).message})`);
  }
  return parseLibrary(bytes, { file: url });
}
