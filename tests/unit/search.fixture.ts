/**
 * Synthetic motion for the search tests: an articulated humanoid (HUMANOID, real forward
 * kinematics) whose joints swing smoothly with seeded frequencies and phases while its root walks
 * and turns. Deterministic for a seed.
 */
import { BODY_FRAME_STRIDE, BODY_STRIDE, JOINT_COUNT, POSE_JOINT_ROT, POSE_STRIDE } from '../../src/core/character/layout.ts';
import { HUMANOID, HUMANOID_STANDING_ROOT_HEIGHT } from '../../src/core/character/humanoid.ts';
import type { Clip, MotionLibrary } from '../../src/core/motion/clip.ts';
import { bodyTransformsOf } from '../../src/core/motion/fk.ts';
import { quatFromAxisAngle, quatMul } from '../../src/core/motion/quat.ts';

/** A small seeded generator (xorshift32), uniform in [0, 1). */
export function rng(seed: number): () => number {
  let s = seed >>> 0 || 0x9e3779b9;
  return () => {
    s ^= s << 13;
    s >>>= 0;
    s ^= s >>> 17;
    s ^= s << 5;
    s >>>= 0;
    return s / 4294967296;
  };
}

export interface SyntheticOptions {
  seconds: number;
  fps: number;
  seed: number;
  /** Root speed, m/s. */
  speed?: number;
  /** Turning rate, rad/s. */
  turn?: number;
}

/** A clip of the humanoid moving smoothly; each seed gives a different motion. */
export function syntheticClip(name: string, o: SyntheticOptions): Clip {
  const r = rng(o.seed);
  const frameCount = Math.round(o.seconds * o.fps) + 1;
  const poses = new Float32Array(frameCount * POSE_STRIDE);
  const freq: number[] = [];
  const phase: number[] = [];
  const amp: number[] = [];
  const axis: [number, number, number][] = [];
  for (let j = 0; j < JOINT_COUNT; j++) {
    freq.push(0.4 + 1.6 * r());
    phase.push(2 * Math.PI * r());
    amp.push(0.15 + 0.6 * r());
    const ax = r() - 0.5, ay = r() - 0.5, az = r() - 0.5;
    const n = Math.hypot(ax, ay, az) || 1;
    axis.push([ax / n, ay / n, az / n]);
  }
  const speed = o.speed ?? 0.3 + r();
  const turn = o.turn ?? (r() - 0.5) * 1.5;
  const tiltF = 0.3 + r();
  const tiltP = 2 * Math.PI * r();
  let x = (r() - 0.5) * 4;
  let z = (r() - 0.5) * 4;
  let heading = 2 * Math.PI * r();
  const q = new Float64Array(8);
  for (let f = 0; f < frameCount; f++) {
    const t = f / o.fps;
    const p = f * POSE_STRIDE;
    if (f > 0) {
      heading += turn / o.fps;
      x += (speed / o.fps) * Math.sin(heading);
      z += (speed / o.fps) * Math.cos(heading);
    }
    poses[p] = x;
    poses[p + 1] = HUMANOID_STANDING_ROOT_HEIGHT - 0.05 + 0.05 * Math.sin(2 * Math.PI * tiltF * t);
    poses[p + 2] = z;
    quatFromAxisAngle(0, 1, 0, heading, q, 0);
    quatFromAxisAngle(1, 0, 0, 0.25 * Math.sin(2 * Math.PI * tiltF * t + tiltP), q, 4);
    quatMul(q, 0, q, 4, poses, p + 3);
    for (let j = 0; j < JOINT_COUNT; j++) {
      const a = axis[j]!;
      quatFromAxisAngle(a[0], a[1], a[2], amp[j]! * Math.sin(2 * Math.PI * freq[j]! * t + phase[j]!), poses, p + POSE_JOINT_ROT + 4 * j);
    }
  }
  return {
    name,
    fps: o.fps,
    frameCount,
    mirrored: false,
    source: `synthetic seed ${o.seed}`,
    poses,
    bodies: bodyTransformsOf(HUMANOID, poses, frameCount),
  };
}

/** A library of `count` synthetic clips with assorted rates (16 to 60 fps) and lengths. */
export function syntheticLibrary(count: number, seed: number, seconds = 3): MotionLibrary {
  const r = rng(seed);
  const rates = [16, 24, 30, 60];
  const clips: Clip[] = [];
  for (let c = 0; c < count; c++) {
    clips.push(
      syntheticClip(`synthetic_${c}`, { seconds: seconds * (0.6 + 0.8 * r()), fps: rates[c % rates.length]!, seed: seed * 1000 + c + 1 }),
    );
  }
  return { clips };
}

/**
 * Turns frames of body transforms about +Y by `yaw` radians (about the world origin) and then moves
 * them by (dx, 0, dz), in place.
 */
export function moveFrames(bodies: Float32Array | Float64Array, yaw: number, dx: number, dz: number): void {
  const c = Math.cos(yaw);
  const s = Math.sin(yaw);
  const sh = Math.sin(yaw / 2);
  const ch = Math.cos(yaw / 2);
  for (let k = 0; k < bodies.length; k += BODY_STRIDE) {
    const x = bodies[k]!;
    const z = bodies[k + 2]!;
    bodies[k] = c * x + s * z + dx;
    bodies[k + 2] = -s * x + c * z + dz;
    const qx = bodies[k + 3]!, qy = bodies[k + 4]!, qz = bodies[k + 5]!, qw = bodies[k + 6]!;
    bodies[k + 3] = ch * qx + sh * qz;
    bodies[k + 4] = ch * qy + sh * qw;
    bodies[k + 5] = ch * qz - sh * qx;
    bodies[k + 6] = ch * qw - sh * qy;
  }
}

/** Frame count of a body-transform array. */
export function framesOf(bodies: Float32Array | Float64Array): number {
  return bodies.length / BODY_FRAME_STRIDE;
}
