/**
 * Where the shipped motion library lives, and a fetch-based loader for the page (and any runtime
 * with fetch). Node code that reads files uses node-library.ts instead.
 */
import type { MotionLibrary } from './clip.ts';
import { parseLibrary } from './library-file.ts';

/** File name of the shipped library (DeepMimic clips from pybullet 3.2.7, each also mirrored). */
export const SHIPPED_LIBRARY_FILE = 'deepmimic.burstlib';
/** Its path inside the repository's public/ folder, which vite serves at the site root. */
export const SHIPPED_LIBRARY_PUBLIC_PATH = `motions/${SHIPPED_LIBRARY_FILE}`;
/** Where the demo site serves it: `/motions/deepmimic.burstlib` (a game's bundle serves it elsewhere: fetchShippedLibrary). */
export const SHIPPED_LIBRARY_URL = `/${SHIPPED_LIBRARY_PUBLIC_PATH}`;

/**
 * Fetches and parses a .burstlib file. Throws `Burst.Library: URL: ...` on HTTP or format errors.
 * The URL is required: a bundled game serves the shipped library at a hashed path of its own, so
 * there is no default that would work there (fetchShippedLibrary from 'burst/shipped-library'
 * knows it).
 */
export async function fetchLibrary(url: string): Promise<MotionLibrary> {
  if (typeof url !== 'string' || url === '') {
    throw new Error(`Burst.Library: fetchLibrary needs the URL of a .burstlib file, got ${url === '' ? 'an empty string' : String(url)}; for the shipped library, use fetchShippedLibrary() from 'burst/shipped-library'`);
  }
  const res = await fetch(url);
  if (!res.ok) throw new Error(`Burst.Library: ${url}: HTTP ${res.status} ${res.statusText}`);
  return parseLibrary(new Uint8Array(await res.arrayBuffer()), { file: url });
}
