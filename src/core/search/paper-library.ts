/**
 * A library the size of the paper's (110 clips of 3 to 10 s; section 5) made from a real one, for
 * benchmarks and scale tests. Each new clip strings together time-warped pieces of the real clips
 * (the shipped library holds each clip and its mirror), each piece turned and moved so that it
 * starts where and facing as the last one ended, with a 0.2 s cross-fade between pieces, and a
 * small smooth per-clip perturbation of every joint. Seeded: the same inputs give the same library;
 * no two clips are identical.
 */
import { HUMANOID } from '../character/humanoid.ts';
import { JOINT_COUNT, POSE_JOINT_ROT, POSE_ROOT_ROT, POSE_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import type { Clip, MotionLibrary } from '../motion/clip.ts';
import { bodyTransformsOf } from '../motion/fk.ts';
import { quatFromAxisAngle, quatMul } from '../motion/quat.ts';
import { clipDuration, interpolatePoses, samplePose } from '../motion/sample.ts';
import { headingOf } from './frame-math.ts';
import { dcos, dsin } from '../motion/dmath.ts';

export interface PaperLibraryOptions {
  /** Number of clips (default 110). */
  count: number;
  /** Clip lengths are uniform in [minSeconds, maxSeconds] (defaults 3 and 10). */
  minSeconds: number;
  maxSeconds: number;
  /** Frame rate of the new clips (default 30). */
  fps: number;
  /** Largest joint perturbation, radians (default 0.04). */
  perturbation: number;
  seed: number;
}

export const DEFAULT_PAPER_LIBRARY: PaperLibraryOptions = {
  count: 110,
  minSeconds: 3,
  maxSeconds: 10,
  fps: 30,
  perturbation: 0.04,
  seed: 1,
};

/** Seeded uniform [0, 1) numbers (xorshift32). */
export function seededRandom(seed: number): () => number {
  let s = (seed >>> 0) ^ 0x6d2b79f5 || 1;
  return () => {
    s ^= s << 13;
    s >>>= 0;
    s ^= s >>> 17;
    s ^= s << 5;
    s >>>= 0;
    return s / 4294967296;
  };
}

interface Piece {
  clip: Clip;
  /** Source time at the piece's output start, s. */
  t0: number;
  /** Output time at which the piece starts, s. */
  start: number;
  rate: number;
  amp: number;
  freq: number;
  /** Ground alignment: yaw about +Y then (dx, dz). */
  yaw: number;
  dx: number;
  dz: number;
}

const _q = new Float64Array(8);

function sourceTime(p: Piece, t: number): number {
  const d = t - p.start;
  return p.t0 + p.rate * d + p.amp * dsin(2 * Math.PI * p.freq * d);
}

/** The piece's pose at output time t, aligned on the ground, into out at oo. */
function samplePiece(p: Piece, t: number, out: Float64Array, oo: number): void {
  samplePose(p.clip, sourceTime(p, t), out, oo);
  const c = dcos(p.yaw);
  const s = dsin(p.yaw);
  const x = out[oo]!;
  const z = out[oo + 2]!;
  out[oo] = c * x + s * z + p.dx;
  out[oo + 2] = -s * x + c * z + p.dz;
  quatFromAxisAngle(0, 1, 0, p.yaw, _q, 0);
  for (let k = 0; k < 4; k++) _q[4 + k] = out[oo + POSE_ROOT_ROT + k]!;
  quatMul(_q, 0, _q, 4, out, oo + POSE_ROOT_ROT);
}

/** Builds the paper-size library from `base` (its clips are read, not changed). */
export function paperSizeLibrary(
  base: MotionLibrary,
  options: Partial<PaperLibraryOptions> = {},
  def: CharacterDefinition = HUMANOID,
): MotionLibrary {
  const o = { ...DEFAULT_PAPER_LIBRARY, ...options };
  const sources = base.clips.filter((c) => clipDuration(c) >= 0.5);
  if (sources.length === 0) throw new Error('Burst.Search: paper library: no base clip lasts 0.5 s or more');
  const r = seededRandom(o.seed);
  const clips: Clip[] = [];
  const cur = new Float64Array(POSE_STRIDE);
  const prev = new Float64Array(POSE_STRIDE);
  const fade = 0.2;
  for (let k = 0; k < o.count; k++) {
    const seconds = o.minSeconds + (o.maxSeconds - o.minSeconds) * r();
    const frames = Math.round(seconds * o.fps) + 1;
    const poses = new Float32Array(frames * POSE_STRIDE);
    const pieces: Piece[] = [];
    const names: string[] = [];
    let piece: Piece | null = null;
    let last: Piece | null = null;
    let pieceEnd = 0;
    // Per-clip perturbation: each joint turns about a random axis, slowly.
    const pert: number[] = [];
    for (let j = 0; j < JOINT_COUNT; j++) {
      const ax = r() - 0.5, ay = r() - 0.5, az = r() - 0.5;
      const n = Math.hypot(ax, ay, az) || 1;
      pert.push(ax / n, ay / n, az / n, o.perturbation * (0.3 + 0.7 * r()), 0.2 + 0.5 * r(), 2 * Math.PI * r());
    }
    for (let f = 0; f < frames; f++) {
      const t = f / o.fps;
      if (piece === null || t >= pieceEnd) {
        const clip = sources[Math.floor(r() * sources.length)]!;
        const dur = clipDuration(clip);
        const rate = 0.75 + 0.5 * r();
        const t0 = r() * Math.max(0, dur - 0.5);
        const length = Math.min((dur - t0) / (rate + 0.1), 0.8 + 2.2 * r());
        const next: Piece = { clip, t0, start: t, rate, amp: 0.02 * r(), freq: 0.3 + r(), yaw: 0, dx: 0, dz: 0 };
        // Align the new piece's start with where the character is now on the ground.
        samplePiece(next, t, cur, 0);
        if (f === 0) {
          next.yaw = 2 * Math.PI * r();
          next.dx = (r() - 0.5) * 4;
          next.dz = (r() - 0.5) * 4;
        } else {
          const h = headingOf(prev, POSE_ROOT_ROT) - headingOf(cur, POSE_ROOT_ROT);
          const c = dcos(h);
          const s = dsin(h);
          next.yaw = h;
          next.dx = prev[0]! - (c * cur[0]! + s * cur[2]!);
          next.dz = prev[2]! - (-s * cur[0]! + c * cur[2]!);
        }
        last = piece;
        piece = next;
        pieceEnd = t + Math.max(length, 1.5 / o.fps);
        pieces.push(next);
        names.push(clip.name);
      }
      samplePiece(piece, t, cur, 0);
      if (last !== null && t - piece.start < fade) {
        samplePiece(last, t, prev, 0);
        interpolatePoses(prev, 0, cur, 0, (t - piece.start) / fade, cur, 0);
      }
      for (let j = 0; j < JOINT_COUNT; j++) {
        const b = 6 * j;
        quatFromAxisAngle(pert[b]!, pert[b + 1]!, pert[b + 2]!, pert[b + 3]! * dsin(2 * Math.PI * pert[b + 4]! * t + pert[b + 5]!), _q, 0);
        for (let i = 0; i < 4; i++) _q[4 + i] = cur[POSE_JOINT_ROT + 4 * j + i]!;
        quatMul(_q, 4, _q, 0, cur, POSE_JOINT_ROT + 4 * j);
      }
      poses.set(cur, f * POSE_STRIDE);
      prev.set(cur);
    }
    clips.push({
      name: `paper_${String(k).padStart(3, '0')}`,
      fps: o.fps,
      frameCount: frames,
      mirrored: false,
      source: `paper-size library seed ${o.seed}: ${names.join(' + ')}`,
      poses,
      bodies: bodyTransformsOf(def, poses, frames),
    });
  }
  return { clips };
}
