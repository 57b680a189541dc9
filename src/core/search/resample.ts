/**
 * Resampling of body-transform frames (layout.ts: BODY_FRAME_STRIDE floats a frame, each body's
 * world position then world rotation x y z w) from a clip's own rate to the search rate.
 * Positions are interpolated linearly, rotations by slerp on the shorter arc.
 */
import { BODY_COUNT, BODY_FRAME_STRIDE, BODY_STRIDE } from '../character/layout.ts';
import { slerpInto } from './frame-math.ts';

/**
 * Number of frames at `rate` Hz covering a clip of `frameCount` frames at `fps`: the frames at
 * t = k / rate for every t within the clip's duration (frameCount - 1) / fps seconds.
 */
export function resampledFrameCount(frameCount: number, fps: number, rate: number): number {
  if (frameCount <= 0) return 0;
  const duration = (frameCount - 1) / fps;
  return Math.floor(duration * rate + 1e-6) + 1;
}

/**
 * Samples body-transform frames at `time` seconds (clamped to the clip) into out at `outOffset`
 * (BODY_FRAME_STRIDE floats). `bodies` holds frameCount frames at fps.
 */
export function sampleBodiesAt(
  bodies: Float32Array,
  frameCount: number,
  fps: number,
  time: number,
  out: Float32Array | Float64Array,
  outOffset: number,
): void {
  let s = time * fps;
  if (s < 0) s = 0;
  const last = frameCount - 1;
  if (s > last) s = last;
  let i0 = Math.floor(s);
  let a = s - i0;
  // Snap to a source frame when the sample time is on it (up to rounding), so resampling at the
  // clip's own rate reproduces the frames exactly.
  if (a < 1e-6) a = 0;
  else if (a > 1 - 1e-6) {
    a = 0;
    i0 += 1;
  }
  const i1 = i0 < last ? i0 + 1 : last;
  const o0 = i0 * BODY_FRAME_STRIDE;
  const o1 = i1 * BODY_FRAME_STRIDE;
  for (let b = 0; b < BODY_COUNT; b++) {
    const k = b * BODY_STRIDE;
    const oo = outOffset + k;
    if (a === 0) {
      for (let j = 0; j < BODY_STRIDE; j++) out[oo + j] = bodies[o0 + k + j]!;
      continue;
    }
    for (let j = 0; j < 3; j++) {
      const p0 = bodies[o0 + k + j]!;
      out[oo + j] = p0 + (bodies[o1 + k + j]! - p0) * a;
    }
    slerpInto(bodies, o0 + k + 3, bodies, o1 + k + 3, a, out, oo + 3);
  }
}

/**
 * Resamples a whole clip's body frames to `rate` Hz. Returns a new Float32Array of
 * resampledFrameCount(frameCount, fps, rate) * BODY_FRAME_STRIDE floats, owned by the caller.
 */
export function resampleBodies(bodies: Float32Array, frameCount: number, fps: number, rate: number): Float32Array {
  const n = resampledFrameCount(frameCount, fps, rate);
  const out = new Float32Array(n * BODY_FRAME_STRIDE);
  for (let k = 0; k < n; k++) sampleBodiesAt(bodies, frameCount, fps, k / rate, out, k * BODY_FRAME_STRIDE);
  return out;
}
