/**
 * Whole-clip operations: build a clip from poses, mirror it left-right, resample it. Each returns a
 * new Clip that owns new arrays (the input is not modified).
 */
import { HUMANOID } from '../character/humanoid.ts';
import { JOINT_COUNT, MIRROR_BODY, POSE_JOINT_ROT, POSE_ROOT_ROT, POSE_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import type { Clip } from './clip.ts';
import { bodyTransformsOf } from './fk.ts';
import { clipDuration, samplePose } from './sample.ts';
import { echo } from '../echo.ts';
import { MAX_CLIP_FRAMES, MAX_CLIP_SECONDS, MAX_FPS, MIN_FPS } from './limits.ts';
import { poseFault } from './validate.ts';
import { datan2, dcos, dsin } from './dmath.ts';

/** Suffix of a mirrored clip's name. */
export const MIRRORED_SUFFIX = ' (mirrored)';

/** Joint j mirrors to MIRROR_JOINT[j] (from MIRROR_BODY: joint j attaches body j + 1). */
export const MIRROR_JOINT: readonly number[] = Array.from({ length: JOINT_COUNT }, (_, j) => MIRROR_BODY[j + 1]! - 1);

/** Throws `Burst.Clip: NAME: ...` unless fps lies in [MIN_FPS, MAX_FPS] (limits.ts). */
function checkFps(name: string, fps: number): void {
  if (!(fps >= MIN_FPS && fps <= MAX_FPS)) throw new Error(`Burst.Clip: ${echo(name)}: fps ${fps} is out of range (${MIN_FPS} to ${MAX_FPS})`);
}

/** Throws `Burst.Clip: NAME: ...` when frameCount frames at fps exceed MAX_CLIP_FRAMES or MAX_CLIP_SECONDS. */
function checkLength(name: string, fps: number, frameCount: number): void {
  if (frameCount > MAX_CLIP_FRAMES) throw new Error(`Burst.Clip: ${echo(name)}: ${frameCount} frames, more than ${MAX_CLIP_FRAMES} (the most a clip may hold)`);
  const seconds = (frameCount - 1) / fps;
  if (seconds > MAX_CLIP_SECONDS) {
    throw new Error(`Burst.Clip: ${echo(name)}: ${frameCount} frames at ${fps} fps is ${Number(seconds.toFixed(3))} s, longer than ${MAX_CLIP_SECONDS} s`);
  }
}

/**
 * Makes a clip from poses (frameCount * POSE_STRIDE floats, which the clip then owns), computing its
 * bodies by forward kinematics of `def` (HUMANOID by default). Refuses (`Burst.Clip: NAME: ...`) a
 * frame rate outside [MIN_FPS, MAX_FPS], more than MAX_CLIP_FRAMES frames or MAX_CLIP_SECONDS
 * (limits.ts), and any pose that fails validate.ts's poseFault (a non-finite value, a root beyond
 * 100 km, a quaternion that is not of unit norm), naming the frame and value.
 */
export function makeClip(
  name: string,
  fps: number,
  poses: Float32Array,
  opts: { mirrored?: boolean; source?: string; def?: CharacterDefinition } = {},
): Clip {
  checkFps(name, fps);
  if (poses.length === 0 || poses.length % POSE_STRIDE !== 0) {
    throw new Error(`Burst.Clip: ${echo(name)}: expected a positive multiple of ${POSE_STRIDE} floats, got ${poses.length}`);
  }
  const frameCount = poses.length / POSE_STRIDE;
  checkLength(name, fps, frameCount);
  const fault = poseFault(poses, frameCount);
  if (fault !== null) throw new Error(`Burst.Clip: ${echo(name)}: ${fault}`);
  return {
    name,
    fps,
    frameCount,
    mirrored: opts.mirrored ?? false,
    source: opts.source ?? '',
    poses,
    bodies: bodyTransformsOf(opts.def ?? HUMANOID, poses, frameCount),
  };
}

/**
 * Mirrors a clip left-right across the character's sagittal plane at its first frame: the vertical
 * plane through the first frame's root position that contains the root's forward (+Z body axis)
 * direction, projected on the ground. The mirrored clip starts where and facing as the original
 * did; left and right limbs swap (MIRROR_BODY). Mirroring twice gives back the original (to float
 * rounding). The name gains or loses MIRRORED_SUFFIX and `mirrored` flips.
 *
 * How: in a frame whose origin is the first root position and whose +Z is the heading, the mirror
 * is x -> -x. A rotation's quaternion (x, y, z, w) there becomes (x, -y, -z, w); joint rotations
 * are relative to body frames, which the skeleton's own symmetry (left offsets = right offsets with
 * x negated) lets us mirror the same way, between mirrored joints.
 */
export function mirrorClip(clip: Clip, def: CharacterDefinition = HUMANOID): Clip {
  const n = clip.frameCount;
  const src = clip.poses;
  const out = new Float32Array(src.length);
  // Heading of the first frame: the root's +Z axis projected onto the ground.
  const qx = src[POSE_ROOT_ROT]!, qy = src[POSE_ROOT_ROT + 1]!, qz = src[POSE_ROOT_ROT + 2]!, qw = src[POSE_ROOT_ROT + 3]!;
  let fx = 2 * (qx * qz + qw * qy);
  let fz = 1 - 2 * (qx * qx + qy * qy);
  const fl = Math.hypot(fx, fz);
  if (fl < 1e-9) { fx = 0; fz = 1; } else { fx /= fl; fz /= fl; }
  // Reflection across the plane with horizontal normal nrm = heading x up = (fz, 0, -fx).
  const nx = fz, nz = -fx;
  const ox = src[0]!, oz = src[2]!;
  for (let i = 0; i < n; i++) {
    const p = i * POSE_STRIDE;
    // Position: p' = p - 2 n (n . (p - o))
    const dx = src[p]! - ox, dz = src[p + 2]! - oz;
    const d = nx * dx + nz * dz;
    out[p] = src[p]! - 2 * d * nx;
    out[p + 1] = src[p + 1]!;
    out[p + 2] = src[p + 2]! - 2 * d * nz;
    mirrorRootQuat(src, p + POSE_ROOT_ROT, out, p + POSE_ROOT_ROT, nx, nz);
    for (let j = 0; j < JOINT_COUNT; j++) {
      const a = p + POSE_JOINT_ROT + 4 * j;
      const b = p + POSE_JOINT_ROT + 4 * MIRROR_JOINT[j]!;
      out[b] = src[a]!;
      out[b + 1] = -src[a + 1]!;
      out[b + 2] = -src[a + 2]!;
      out[b + 3] = src[a + 3]!;
    }
  }
  const name = clip.name.endsWith(MIRRORED_SUFFIX)
    ? clip.name.slice(0, -MIRRORED_SUFFIX.length)
    : clip.name + MIRRORED_SUFFIX;
  return makeClip(name, clip.fps, out, { mirrored: !clip.mirrored, source: clip.source, def });
}

/**
 * The root rotation under the mirror: R' = M R Mx, where M = I - 2 n n^T is the world reflection
 * and Mx = diag(-1, 1, 1) the reflection of the body frame. Writing M = H Mx H^T with H the heading
 * rotation about Y (n = H x), R' = H (Mx (H^T R) Mx); conjugating by Mx maps a quaternion
 * (x, y, z, w) to (x, -y, -z, w), and H, H^T are plain quaternion products.
 */
function mirrorRootQuat(src: Float32Array, so: number, out: Float32Array, oo: number, nx: number, nz: number): void {
  // H rotates +X to n about Y: angle a with cos a = nx, -sin a = nz (Y rotation maps x to (cos a, 0, -sin a)).
  const a = datan2(-nz, nx);
  const hs = dsin(a / 2), hc = dcos(a / 2); // H = (0, hs, 0, hc)
  const x = src[so]!, y = src[so + 1]!, z = src[so + 2]!, w = src[so + 3]!;
  // A = conj(H) q
  const ax = hc * x - hs * z;
  const ay = -(hc * y - hs * w); // the Mx conjugation negates y and z
  const az = -(hc * z + hs * x);
  const aw = hc * w + hs * y;
  // out = H A
  out[oo] = hc * ax + hs * az;
  out[oo + 1] = hc * ay + hs * aw;
  out[oo + 2] = hc * az - hs * ax;
  out[oo + 3] = hc * aw - hs * ay;
}

/**
 * Resamples a clip onto `fps` frames per second over the same duration (slerp between frames).
 * fps must lie in [MIN_FPS, MAX_FPS] and the result within MAX_CLIP_FRAMES (limits.ts); both are
 * checked before anything is allocated.
 */
export function resampleClip(clip: Clip, fps: number, def: CharacterDefinition = HUMANOID): Clip {
  checkFps(clip.name, fps);
  const duration = clipDuration(clip);
  const n = Math.max(1, Math.floor(duration * fps + 1e-6) + 1);
  checkLength(clip.name, fps, n);
  const poses = new Float32Array(n * POSE_STRIDE);
  for (let i = 0; i < n; i++) samplePose(clip, i / fps, poses, i * POSE_STRIDE);
  return makeClip(clip.name, fps, poses, { mirrored: clip.mirrored, source: clip.source, def });
}
