/**
 * Motion benchmarks: loading the shipped library (parse + FK of every frame), FK per frame, pose
 * sampling, and BVH parsing and retargeting of a long file. Medians of several runs.
 */
import { readFileSync } from 'node:fs';
import { HUMANOID } from '../src/core/character/humanoid.ts';
import { BODY_FRAME_STRIDE, POSE_STRIDE } from '../src/core/character/layout.ts';
import { parseBvh } from '../src/core/motion/bvh-parse.ts';
import { retargetBvh } from '../src/core/motion/bvh-retarget.ts';
import { writeBvh } from '../src/core/motion/bvh-write.ts';
import { resampleClip } from '../src/core/motion/clip-ops.ts';
import { computeBodyTransforms } from '../src/core/motion/fk.ts';
import { findClip, parseLibrary } from '../src/core/motion/library-file.ts';
import { shippedLibraryPath } from '../src/core/motion/node-library.ts';
import { samplePose } from '../src/core/motion/sample.ts';

function median(xs: number[]): number {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.floor(s.length / 2)]!;
}
function time(runs: number, f: () => void): number {
  const t: number[] = [];
  for (let i = 0; i < runs; i++) {
    const t0 = performance.now();
    f();
    t.push(performance.now() - t0);
  }
  return median(t);
}

export default async (): Promise<object> => {
  const bytes = readFileSync(shippedLibraryPath());
  let frames = 0;
  const loadMs = time(7, () => {
    const lib = parseLibrary(bytes);
    frames = lib.clips.reduce((n, c) => n + c.frameCount, 0);
  });
  const lib = parseLibrary(bytes);
  const all = new Float32Array(frames * POSE_STRIDE);
  let o = 0;
  for (const c of lib.clips) { all.set(c.poses, o); o += c.poses.length; }
  const out = new Float32Array(frames * BODY_FRAME_STRIDE);
  const fkMs = time(9, () => computeBodyTransforms(HUMANOID, all, frames, out));
  const walk = findClip(lib, 'humanoid3d_walk')!;
  const pose = new Float32Array(POSE_STRIDE);
  const samples = 100000;
  const sampleMs = time(5, () => { for (let i = 0; i < samples; i++) samplePose(walk, (i % 1000) * 0.00123, pose); });
  // A long BVH: the walk resampled to 120 fps and repeated to 30000 frames, in centimetres.
  const long = resampleClip(walk, 120);
  const reps = Math.ceil(30000 / long.frameCount);
  const poses = new Float32Array(reps * long.poses.length);
  for (let r = 0; r < reps; r++) poses.set(long.poses, r * long.poses.length);
  const text = writeBvh({ ...long, frameCount: reps * long.frameCount, poses });
  const parseMs = time(5, () => parseBvh(text, 'long.bvh'));
  const bvh = parseBvh(text, 'long.bvh');
  const retargetMs = time(5, () => retargetBvh(bvh, { map: 'burst' }));
  return {
    library: { clips: lib.clips.length, frames, load_ms: +loadMs.toFixed(2), bytes: bytes.length },
    fk: { frames, ms: +fkMs.toFixed(2), us_per_frame: +((1000 * fkMs) / frames).toFixed(3) },
    sample_pose_ns: +((1e6 * sampleMs) / samples).toFixed(1),
    bvh_parse: { frames: bvh.frameCount, channels: bvh.channelCount, mb: +(text.length / 1e6).toFixed(2), ms: +parseMs.toFixed(1), mb_per_s: +(text.length / 1e3 / parseMs).toFixed(1) },
    bvh_retarget: { frames: bvh.frameCount, ms: +retargetMs.toFixed(1), frames_per_s: Math.round((1000 * bvh.frameCount) / retargetMs) },
  };
};
