/**
 * Does a library fit a character? Clips are poses (joint rotations and a root position) recorded
 * for one skeleton; played on a character with longer or shorter legs, the root stays where it was
 * and the feet go into the ground or float above it. createResponder refuses such a pair, with the
 * depth and what to do, rather than let a response sink without a word.
 */
import { BODY_FRAME_STRIDE, POSE_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import type { MotionLibrary } from '../motion/clip.ts';
import { computeBodyTransforms } from '../motion/fk.ts';
import { frameLowestY } from './quality.ts';

/** How far the typical frame's lowest point may be from the ground, metres (captured clips dip a few cm). */
export const FIT_TOLERANCE = 0.04;

/**
 * The median, over up to 8 frames of each clip, of the character's lowest point (metres; 0: on
 * the ground, negative: in it) when it plays the library's poses.
 */
export function libraryGroundOffset(def: CharacterDefinition, library: MotionLibrary): number {
  const lows: number[] = [];
  const bodies = new Float32Array(BODY_FRAME_STRIDE);
  for (const clip of library.clips) {
    const step = Math.max(1, Math.floor(clip.frameCount / 8));
    for (let f = 0; f < clip.frameCount; f += step) {
      computeBodyTransforms(def, clip.poses, 1, bodies, f * POSE_STRIDE);
      lows.push(frameLowestY(def, bodies, 0));
    }
  }
  if (lows.length === 0) return 0;
  lows.sort((a, b) => a - b);
  return lows[Math.floor(lows.length / 2)]!;
}

/** Throws `Burst.Respond: character: ...` when the library's clips put the character's lowest point more than FIT_TOLERANCE from the ground. */
export function checkProportions(def: CharacterDefinition, library: MotionLibrary): void {
  const off = libraryGroundOffset(def, library);
  if (Math.abs(off) <= FIT_TOLERANCE) return;
  const cm = (v: number) => (v * 100).toFixed(1);
  throw new Error(
    `Burst.Respond: character: "${def.name}" playing the library's clips has its lowest point ${cm(Math.abs(off))} cm ${off < 0 ? 'below' : 'above'} the ground ` +
      `(a typical frame; at most ${cm(FIT_TOLERANCE)} cm allowed): the clips were recorded for other proportions. Retarget them onto this character ` +
      `(bvhToClip(text, file, { def }) or makeClip(..., { def })), or keep the default character and scale only the display (burst/three's BurstRig scales by leg length)`,
  );
}
