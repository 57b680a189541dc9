/**
 * DeepMimic motion files (pybullet_data/data/motions/*.txt) to Burst clips.
 *
 * A DeepMimic file is JSON: { "Loop": "wrap"|"none", "Frames": [[duration, root pos (3), root rot
 * (4, w x y z), chest (4), neck (4), right hip (4), right knee (1), right ankle (4), right shoulder
 * (4), right elbow (1), left hip (4), left knee (1), left ankle (4), left shoulder (4), left elbow
 * (1)], ...] }: 44 numbers a frame, metres and radians, Y up, on the humanoid.urdf skeleton at
 * scale 0.25 (see ../character/humanoid.ts). `duration` is the time to the next frame.
 *
 * Conversion to Burst (all exact except the chest split):
 * - Axes: DeepMimic faces +X with its right side toward +Z; Burst faces +Z with its left side toward
 *   +X. A DeepMimic vector (x, y, z) becomes (-z, y, x), and a quaternion's vector part likewise
 *   (conjugation by that rotation, -90 degrees about Y), so world and joint rotations both carry over.
 * - Quaternions: (w, x, y, z) reordered to (x, y, z, w) and normalised.
 * - The chest joint drives both waist and back: each gets half of the rotation (slerp from the
 *   identity), matched by the placement of the two pivots in humanoid.ts (SPINE_SPLIT).
 * - The 1-DOF knees and elbows rotate about DeepMimic's +Z (the lateral axis, which is Burst's -X);
 *   they become ball-joint rotations about -X by the same angle.
 * - Wrists: identity (DeepMimic's hands are fixed to the forearm).
 * - Timing: the most common duration sets the fps (rounded to a whole number when within 0.01 of
 *   one: 0.016666 s is 60 fps). A file whose durations vary (humanoid3d_roll has one double-length
 *   step) is resampled onto that fps along its own timeline, with slerp.
 */
import { POSE_JOINT_ROT, POSE_STRIDE } from '../character/layout.ts';
import { HUMANOID } from '../character/humanoid.ts';
import type { Clip } from './clip.ts';
import { bodyTransformsOf } from './fk.ts';
import { quatNormalize, quatSlerp } from './quat.ts';
import { interpolatePoses } from './sample.ts';
import { dcos, dsin } from './dmath.ts';

export const DEEPMIMIC_FRAME_LENGTH = 44;

const J = {
  waist: 0, back: 1, neck: 2, rightShoulder: 3, rightElbow: 4, rightWrist: 5, leftShoulder: 6,
  leftElbow: 7, leftWrist: 8, rightHip: 9, rightKnee: 10, rightAnkle: 11, leftHip: 12, leftKnee: 13, leftAnkle: 14,
} as const;

/** Burst joint index and DeepMimic offset of each 4-number (w x y z) joint rotation. */
const BALL: readonly [number, number][] = [
  [J.neck, 12], [J.rightHip, 16], [J.rightAnkle, 21], [J.rightShoulder, 25],
  [J.leftHip, 30], [J.leftAnkle, 35], [J.leftShoulder, 39],
];
/** Burst joint index and DeepMimic offset of each 1-number hinge angle. */
const HINGE: readonly [number, number][] = [[J.rightKnee, 20], [J.rightElbow, 29], [J.leftKnee, 34], [J.leftElbow, 43]];

const _identity = new Float64Array([0, 0, 0, 1]);
const _chest = new Float64Array(4);

/** Writes a DeepMimic quaternion (w x y z at `o` in the frame) into out at oo, as a Burst (x y z w). */
function convertQuat(frame: ArrayLike<number>, o: number, out: Float32Array | Float64Array, oo: number): void {
  const w = frame[o]!, x = frame[o + 1]!, y = frame[o + 2]!, z = frame[o + 3]!;
  out[oo] = -z;
  out[oo + 1] = y;
  out[oo + 2] = x;
  out[oo + 3] = w;
  quatNormalize(out, oo);
}

/**
 * Converts one DeepMimic frame (44 numbers at `offset` of `frame`) into a Burst pose (POSE_STRIDE
 * floats at `outOffset` of `out`). Allocation-free.
 */
export function convertDeepMimicFrame(
  frame: ArrayLike<number>,
  out: Float32Array | Float64Array,
  offset = 0,
  outOffset = 0,
): void {
  const f = frame;
  const b = offset;
  out[outOffset] = -f[b + 3]!;
  out[outOffset + 1] = f[b + 2]!;
  out[outOffset + 2] = f[b + 1]!;
  convertQuat(f, b + 4, out, outOffset + 3);
  convertQuat(f, b + 8, _chest, 0);
  const jr = outOffset + POSE_JOINT_ROT;
  quatSlerp(_identity, 0, _chest, 0, 0.5, out, jr + 4 * J.waist);
  out.set(out.subarray(jr + 4 * J.waist, jr + 4 * J.waist + 4), jr + 4 * J.back);
  for (const [j, o] of BALL) convertQuat(f, b + o, out, jr + 4 * j);
  for (const [j, o] of HINGE) {
    const a = f[b + o]!;
    // About DeepMimic +Z = Burst -X.
    out[jr + 4 * j] = -dsin(a / 2);
    out[jr + 4 * j + 1] = 0;
    out[jr + 4 * j + 2] = 0;
    out[jr + 4 * j + 3] = dcos(a / 2);
  }
  for (const j of [J.rightWrist, J.leftWrist]) {
    out[jr + 4 * j] = 0;
    out[jr + 4 * j + 1] = 0;
    out[jr + 4 * j + 2] = 0;
    out[jr + 4 * j + 3] = 1;
  }
}

/** Converts a DeepMimic position (x, y, z) in its frame to Burst's frame. */
export function deepMimicToBurst(p: readonly number[]): [number, number, number] {
  return [-p[2]!, p[1]!, p[0]!];
}

function fail(file: string, what: string): never {
  throw new Error(`Burst.DeepMimic: ${file}: ${what}`);
}

/**
 * Parses a DeepMimic motion file's text into a Clip (poses converted as above, bodies by FK of
 * HUMANOID). `file` names the file in error messages; `source` is stored in the clip.
 */
export function parseDeepMimic(text: string, name: string, file: string, source: string): Clip {
  let doc: unknown;
  try {
    doc = JSON.parse(text);
  } catch (e) {
    fail(file, `not JSON (${(e as Error).message})`);
  }
  const frames = (doc as { Frames?: unknown }).Frames;
  if (!Array.isArray(frames) || frames.length < 2) fail(file, 'expected a "Frames" array of at least 2 frames');
  const n = frames.length;
  const raw = new Float64Array(n * DEEPMIMIC_FRAME_LENGTH);
  for (let i = 0; i < n; i++) {
    const fr = frames[i] as unknown;
    if (!Array.isArray(fr) || fr.length !== DEEPMIMIC_FRAME_LENGTH) {
      fail(file, `frame ${i}: expected ${DEEPMIMIC_FRAME_LENGTH} numbers, got ${Array.isArray(fr) ? fr.length : typeof fr}`);
    }
    for (let k = 0; k < DEEPMIMIC_FRAME_LENGTH; k++) {
      const v = fr[k] as unknown;
      if (typeof v !== 'number' || !Number.isFinite(v)) fail(file, `frame ${i}: value ${k}: expected a finite number, got ${String(v)}`);
      raw[i * DEEPMIMIC_FRAME_LENGTH + k] = v;
    }
  }
  // Timeline: frame i at the sum of the durations before it. The last frame's duration is unused.
  const times = new Float64Array(n);
  const counts = new Map<number, number>();
  for (let i = 1; i < n; i++) {
    const d = raw[(i - 1) * DEEPMIMIC_FRAME_LENGTH]!;
    if (!(d > 0)) fail(file, `frame ${i - 1}: expected a positive duration, got ${d}`);
    times[i] = times[i - 1]! + d;
    const key = Math.round(d * 1e6);
    counts.set(key, (counts.get(key) ?? 0) + 1);
  }
  let common = 0, best = -1;
  for (const [k, c] of counts) if (c > best) { best = c; common = k; }
  const rawFps = 1e6 / common;
  const fps = Math.abs(rawFps - Math.round(rawFps)) < 0.01 ? Math.round(rawFps) : rawFps;
  const src = new Float32Array(n * POSE_STRIDE);
  for (let i = 0; i < n; i++) convertDeepMimicFrame(raw, src, i * DEEPMIMIC_FRAME_LENGTH, i * POSE_STRIDE);
  let poses = src;
  let frameCount = n;
  if (counts.size > 1) {
    const duration = times[n - 1]!;
    frameCount = Math.floor(duration * fps + 1e-6) + 1;
    poses = new Float32Array(frameCount * POSE_STRIDE);
    let k = 0;
    for (let i = 0; i < frameCount; i++) {
      const t = i / fps;
      while (k < n - 2 && times[k + 1]! <= t) k++;
      const u = Math.min(1, Math.max(0, (t - times[k]!) / (times[k + 1]! - times[k]!)));
      interpolatePoses(src, k * POSE_STRIDE, src, (k + 1) * POSE_STRIDE, u, poses, i * POSE_STRIDE);
    }
  }
  return {
    name,
    fps,
    frameCount,
    mirrored: false,
    source,
    poses,
    bodies: bodyTransformsOf(HUMANOID, poses, frameCount),
  };
}
