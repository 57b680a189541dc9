/**
 * The hand-back: where a response leaves the recipient, so that a game plays on from there in
 * the clip the last burst found (types.ts HandBack).
 */
import { POSE_ROOT_ROT, POSE_STRIDE } from '../character/layout.ts';
import type { Clip } from '../motion/clip.ts';
import { headingOf, type Placement } from './placement.ts';
import type { HandBack } from './types.ts';

/**
 * The hand-back of a track whose last burst starts at frame `start` (display frames at `fps`):
 * its transition has K + 1 frames, then the found clip `mClip` from clip time m.clipTime plays,
 * placed by `placement`, to the end of `poses`.
 */
export function handBackOf(last: { K: number; m: { clipTime: number }; mClip: Clip; placement: Placement }, start: number, poses: Float32Array, fps: number): HandBack {
  const n = poses.length / POSE_STRIDE;
  const fromFrame = Math.min(n, start + last.K + 1);
  // Frame start + K is the transition's last, the clip at m.clipTime; each frame after it 1/fps on.
  const clipTimes = new Float32Array(n - fromFrame);
  for (let i = 0; i < clipTimes.length; i++) clipTimes[i] = last.m.clipTime + (i + 1) / fps;
  const o = (n - 1) * POSE_STRIDE;
  return {
    clip: last.mClip.name,
    mirrored: last.mClip.mirrored,
    placement: { yaw: last.placement.yaw, x: last.placement.x, z: last.placement.z },
    clipTime: last.m.clipTime + (n - 1 - (start + last.K)) / fps,
    position: [poses[o]!, poses[o + 1]!, poses[o + 2]!],
    heading: headingOf(poses, o + POSE_ROOT_ROT),
    fromFrame,
    clipTimes,
  };
}
