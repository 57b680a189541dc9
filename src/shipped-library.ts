/**
 * The shipped motion library (public/motions/deepmimic.burstlib: the DeepMimic clips, each also
 * mirrored) as a URL that bundlers understand, for pages and games that embed Burst:
 *
 *   import { fetchShippedLibrary } from 'burst/shipped-library';
 *   const library = await fetchShippedLibrary();
 *
 * A separate entry point on purpose: a bundler copies the 1 MB file into a build only when this
 * module is imported. In Node, use loadShippedLibrary() from 'burst/node' (Node's fetch does not
 * read file: URLs).
 */
import type { MotionLibrary } from './core/motion/clip.ts';
import { fetchLibrary } from './core/motion/shipped.ts';

/**
 * Absolute URL of the shipped library file. In a bundled page it is the hashed asset the bundler
 * emitted; in Node, the file: URL inside the installed package.
 */
export const SHIPPED_LIBRARY_ASSET_URL: string = new URL('../public/motions/deepmimic.burstlib', import.meta.url).href;

/** Fetches and parses the shipped library (page, worker, any runtime whose fetch reads the URL). */
export function fetchShippedLibrary(): Promise<MotionLibrary> {
  return fetchLibrary(SHIPPED_LIBRARY_ASSET_URL);
}
