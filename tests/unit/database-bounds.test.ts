/**
 * The search database takes clips built by hand too (not only through makeClip, which checks
 * them): one with a frame rate or a length beyond limits.ts is refused by name before the
 * resampling allocates for it.
 */
import { expect, test } from 'vitest';
import { BODY_FRAME_STRIDE, POSE_STRIDE } from '../../src/core/character/layout.ts';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import type { Clip } from '../../src/core/motion/clip.ts';
import { buildSearchDatabase } from '../../src/core/search/database.ts';

function handMade(fps: number, frameCount: number): Clip {
  return {
    name: 'by hand', fps, frameCount, mirrored: false, source: '',
    poses: new Float32Array(frameCount * POSE_STRIDE), bodies: new Float32Array(frameCount * BODY_FRAME_STRIDE),
  };
}

test('a clip at 1e-4 fps (hours per frame) is refused by name, before anything is resampled', () => {
  expect(() => buildSearchDatabase({ clips: [handMade(1e-4, 20)] }, HUMANOID)).toThrow(/clip 0 "by hand": fps must be from 1 to 1000, got 0.0001/);
});

test('a clip longer than an hour is refused by name', () => {
  expect(() => buildSearchDatabase({ clips: [handMade(1, 3700)] }, HUMANOID)).toThrow(/clip 0 "by hand": 3699 s long, more than 3600 s/);
});
