/**
 * Bounds on motion data, checked at every entry (BVH parse, library read, import flags,
 * resampling, makeClip), so that no input file or flag can make Burst allocate without limit.
 */

/** Lowest frame rate a clip may have, frames per second (a BVH Frame Time of at most 1 s). */
export const MIN_FPS = 1;
/** Highest frame rate a clip may have, frames per second (a BVH Frame Time of at least 1 ms). */
export const MAX_FPS = 1000;
/** Longest clip, seconds ((frameCount - 1) / fps): one hour. */
export const MAX_CLIP_SECONDS = 3600;
/** Most frames a clip may hold: an hour at 120 fps (about 310 MB of poses and body transforms). */
export const MAX_CLIP_FRAMES = 432_000;
