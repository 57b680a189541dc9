/**
 * The BVH import worker: parses and retargets dropped files off the page's main thread (a long
 * capture takes a while to tokenise) and sends each clip back with its arrays transferred.
 *
 * In:  { id, text, file, map: preset name | "auto" | user map object, name }
 * Out: { id, ok: true, clip } | { id, ok: false, message } (message from the reader, prefixed Burst.BVH).
 */
import type { BvhMap } from '../core/motion/bvh-maps.ts';
import { bvhToClip } from '../core/motion/bvh-retarget.ts';
import type { Clip } from '../core/motion/clip.ts';

export interface ImportRequest {
  id: number;
  text: string;
  file: string;
  map: string | BvhMap;
  /** Clip name to give the result (unique in the page's library). */
  name: string;
}

export type ImportReply = { id: number; ok: true; clip: Clip } | { id: number; ok: false; message: string };

addEventListener('message', (e: MessageEvent<ImportRequest>) => {
  const { id, text, file, map, name } = e.data;
  try {
    const clip = bvhToClip(text, file, { map, name, source: `${file} (dropped on the page)` });
    postMessage({ id, ok: true, clip } satisfies ImportReply, [clip.poses.buffer, clip.bodies.buffer]);
  } catch (err) {
    const message = err instanceof Error ? err.message : String(err);
    // Every message names the dropped file (makeClip's name the clip, which may differ from it).
    postMessage({ id, ok: false, message: message.includes(file) ? message : `Burst.App: ${file}: ${message}` } satisfies ImportReply);
  }
});
