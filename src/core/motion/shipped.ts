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
/** URL for the page: `/motions/deepmimic.burstlib` (prefix vite's BASE_URL when not served at /). */
export const SHIPPED_LIBRARY_URL = `/${SHIPPED_LIBRARY_PUBLIC_PATH}`;

/** Fetches and parses a .burstlib file. Throws `Burst.Library: URL: ...` on HTTP or format errors. */
export async function fetchLibrary(url: string = SHIPPED_LIBRARY_URL): Promise<MotionLibrary> {
  const res = await fetch(url);
  if (!res.ok) throw new Error(`Burst.Library: ${url}: HTTP ${res.status} ${res.statusText}`);
  return parseLibrary(new Uint8Array(await res.arrayBuffer()), { file: url });
}
