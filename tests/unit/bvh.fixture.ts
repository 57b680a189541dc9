/**
 * Shared by the BVH tests: the fixture files' text, the poses they were made from, and the largest
 * difference between two pose arrays.
 */
import { readFileSync } from 'node:fs';
import { POSE_STRIDE } from '../../src/core/character/layout.ts';
import { quatAngleBetween } from '../../src/core/motion/quat.ts';

export const fixture = (name: string) => readFileSync(new URL(`../fixtures/bvh/${name}`, import.meta.url), 'utf8');
export const source = JSON.parse(fixture('source-poses.json')) as { fps: number; frames: number; poses: number[] };

/** Largest rotation difference (radians) and root position difference (metres) between two pose arrays. */
export function poseDiff(a: ArrayLike<number>, b: ArrayLike<number>, frames: number): { rot: number; pos: number } {
  let rot = 0, pos = 0;
  for (let f = 0; f < frames; f++) {
    const o = f * POSE_STRIDE;
    for (let k = 0; k < 3; k++) pos = Math.max(pos, Math.abs(a[o + k]! - b[o + k]!));
    for (let q = 3; q < POSE_STRIDE; q += 4) rot = Math.max(rot, quatAngleBetween(a as Float32Array, o + q, b as Float32Array, o + q));
  }
  return { rot, pos };
}
