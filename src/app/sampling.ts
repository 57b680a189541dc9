/**
 * Display-side sampling between frames: a track of poses (POSE_STRIDE floats a frame) or a clip's
 * precomputed body transforms (BODY_FRAME_STRIDE floats a frame), at any time in seconds, into one
 * frame of body transforms. Positions are interpolated linearly, rotations by normalised lerp on
 * the shorter arc (frames are 1/30 s or closer, where nlerp and slerp differ by under 0.1 degree).
 *
 * Times outside [0, duration] clamp to the first or last frame. Allocation-free.
 */
import { BODY_COUNT, BODY_FRAME_STRIDE, BODY_STRIDE, POSE_STRIDE } from '../core/character/layout.ts';
import type { CharacterDefinition } from '../core/character/types.ts';
import { computeBodyTransforms } from '../core/motion/fk.ts';

const _a = new Float32Array(BODY_FRAME_STRIDE);
const _b = new Float32Array(BODY_FRAME_STRIDE);

/** out[oo..] = lerp of two body frames at parameter t in [0, 1]. */
export function lerpBodyFrames(
  a: ArrayLike<number>, ao: number,
  b: ArrayLike<number>, bo: number,
  t: number,
  out: Float32Array, oo: number,
): void {
  const s = 1 - t;
  for (let k = 0; k < BODY_COUNT; k++) {
    const i = ao + k * BODY_STRIDE, j = bo + k * BODY_STRIDE, o = oo + k * BODY_STRIDE;
    out[o] = s * a[i]! + t * b[j]!;
    out[o + 1] = s * a[i + 1]! + t * b[j + 1]!;
    out[o + 2] = s * a[i + 2]! + t * b[j + 2]!;
    const dot = a[i + 3]! * b[j + 3]! + a[i + 4]! * b[j + 4]! + a[i + 5]! * b[j + 5]! + a[i + 6]! * b[j + 6]!;
    const tb = dot < 0 ? -t : t;
    const x = s * a[i + 3]! + tb * b[j + 3]!;
    const y = s * a[i + 4]! + tb * b[j + 4]!;
    const z = s * a[i + 5]! + tb * b[j + 5]!;
    const w = s * a[i + 6]! + tb * b[j + 6]!;
    const n = 1 / Math.sqrt(x * x + y * y + z * z + w * w);
    out[o + 3] = x * n; out[o + 4] = y * n; out[o + 5] = z * n; out[o + 6] = w * n;
  }
}

/** The frame pair and weight for `time` in a sequence of frameCount frames at fps. */
function bracket(frameCount: number, fps: number, time: number): { i: number; t: number } {
  const f = Math.min(Math.max(time * fps, 0), frameCount - 1);
  const i = Math.min(Math.floor(f), Math.max(frameCount - 2, 0));
  _br.i = i;
  _br.t = frameCount > 1 ? f - i : 0;
  return _br;
}
const _br = { i: 0, t: 0 };

/**
 * Body transforms of a pose track (frameCount * POSE_STRIDE floats at fps) at `time` seconds,
 * through forward kinematics of the two neighbouring frames, into `out` (BODY_FRAME_STRIDE floats).
 */
export function sampleTrack(
  def: CharacterDefinition,
  poses: Float32Array,
  frameCount: number,
  fps: number,
  time: number,
  out: Float32Array,
): void {
  if (frameCount < 1) throw new Error('Burst.App: sampleTrack: the track has no frames');
  const { i, t } = bracket(frameCount, fps, time);
  const j = Math.min(i + 1, frameCount - 1);
  computeBodyTransforms(def, poses, 1, _a, i * POSE_STRIDE, 0);
  computeBodyTransforms(def, poses, 1, _b, j * POSE_STRIDE, 0);
  lerpBodyFrames(_a, 0, _b, 0, t, out, 0);
}

/** Body transforms of precomputed body frames (e.g. Clip.bodies) at `time` seconds into `out`. */
export function sampleBodies(
  bodies: Float32Array,
  frameCount: number,
  fps: number,
  time: number,
  out: Float32Array,
): void {
  if (frameCount < 1) throw new Error('Burst.App: sampleBodies: no frames');
  const { i, t } = bracket(frameCount, fps, time);
  const j = Math.min(i + 1, frameCount - 1);
  lerpBodyFrames(bodies, i * BODY_FRAME_STRIDE, bodies, j * BODY_FRAME_STRIDE, t, out, 0);
}

/** Heading of a root rotation (x y z w at q[o..]): the yaw about +Y of its +Z axis, radians. */
export function headingOf(q: ArrayLike<number>, o: number): number {
  const x = q[o]!, y = q[o + 1]!, z = q[o + 2]!, w = q[o + 3]!;
  // the rotated +Z axis: (2(xz + wy), 2(yz - wx), 1 - 2(x^2 + y^2))
  return Math.atan2(2 * (x * z + w * y), 1 - 2 * (x * x + y * y));
}
