import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { BODY_FRAME_STRIDE, POSE_STRIDE } from '../../src/core/character/layout.ts';
import { parseBvhMap } from '../../src/core/motion/bvh-maps.ts';
import { parseBvh } from '../../src/core/motion/bvh-parse.ts';
import { bvhRestPositions, bvhToClip, detectBvhUnits, retargetBvh } from '../../src/core/motion/bvh-retarget.ts';
import { writeBvh } from '../../src/core/motion/bvh-write.ts';
import type { Clip } from '../../src/core/motion/clip.ts';
import { findClip } from '../../src/core/motion/library-file.ts';
import { loadShippedLibrary } from '../../src/core/motion/node-library.ts';
import { quatAngleBetween } from '../../src/core/motion/quat.ts';

const fixture = (name: string) => readFileSync(new URL(`../fixtures/bvh/${name}`, import.meta.url), 'utf8');
const source = JSON.parse(fixture('source-poses.json')) as { fps: number; frames: number; poses: number[] };
const RIGS = ['cmu-tpose.bvh', 'cmu-apose.bvh', 'mixamo-tpose.bvh', 'mixamo-apose.bvh'];

/** Largest rotation difference (radians) and root position difference (metres) between two pose arrays. */
function poseDiff(a: ArrayLike<number>, b: ArrayLike<number>, frames: number): { rot: number; pos: number } {
  let rot = 0, pos = 0;
  for (let f = 0; f < frames; f++) {
    const o = f * POSE_STRIDE;
    for (let k = 0; k < 3; k++) pos = Math.max(pos, Math.abs(a[o + k]! - b[o + k]!));
    for (let q = 3; q < POSE_STRIDE; q += 4) rot = Math.max(rot, quatAngleBetween(a as Float32Array, o + q, b as Float32Array, o + q));
  }
  return { rot, pos };
}

describe('retargeting BVH rigs onto the Burst character', () => {
  it('CMU- and Mixamo-style rigs in T-pose and A-pose all give the pose they were made from', () => {
    for (const file of RIGS) {
      const clip = bvhToClip(fixture(file), file);
      expect(clip.frameCount, file).toBe(source.frames);
      expect(clip.fps, file).toBe(source.fps);
      const d = poseDiff(clip.poses, source.poses, source.frames);
      expect(d.rot, `${file}: rotation`).toBeLessThan(1e-4);
      expect(d.pos, `${file}: root position`).toBeLessThan(1e-4);
    }
  });

  it('the rigs really differ: arms out sideways in the T-poses, 45 degrees down in the A-poses', () => {
    for (const [file, arm, fore, want] of [
      ['cmu-tpose.bvh', 'LeftArm', 'LeftForeArm', 0],
      ['cmu-apose.bvh', 'LeftArm', 'LeftForeArm', 45],
      ['mixamo-tpose.bvh', 'mixamorig:LeftArm', 'mixamorig:LeftForeArm', 0],
      ['mixamo-apose.bvh', 'mixamorig:LeftArm', 'mixamorig:LeftForeArm', 45],
    ] as const) {
      const b = parseBvh(fixture(file), file);
      const p = bvhRestPositions(b);
      const i = b.joints.findIndex((j) => j.name === arm), k = b.joints.findIndex((j) => j.name === fore);
      const d = [0, 1, 2].map((c) => p[3 * k + c]! - p[3 * i + c]!);
      const below = (Math.atan2(-d[1]!, Math.hypot(d[0]!, d[2]!)) * 180) / Math.PI;
      expect(below, file).toBeCloseTo(want, 3);
    }
  });

  it('a rig facing +X at rest still gives the same world motion', () => {
    const b = parseBvh(fixture('cmu-apose.bvh'), 'cmu-apose.bvh');
    const p = bvhRestPositions(b);
    const l = b.joints.findIndex((j) => j.name === 'LeftUpLeg'), r = b.joints.findIndex((j) => j.name === 'RightUpLeg');
    // left - right points to -Z when facing +X (left = forward x up = +X x +Y = +Z turned)
    expect(p[3 * l + 2]! - p[3 * r + 2]!).toBeLessThan(-0.1);
  });

  it('detects each fixture\'s units', () => {
    expect(detectBvhUnits(parseBvh(fixture('cmu-tpose.bvh'))).units).toBe('cm');
    expect(detectBvhUnits(parseBvh(fixture('cmu-apose.bvh'))).units).toBe('m');
    expect(detectBvhUnits(parseBvh(fixture('mixamo-apose.bvh'))).units).toBe('cm');
  });

  it('a user map (JSON) gives the same clip as the matching preset', () => {
    const map = parseBvhMap(
      JSON.stringify({
        pelvis: 'Hips', abdomen: 'Spine', chest: 'Spine1', head: 'Head',
        leftUpperArm: 'LeftArm', leftForearm: 'LeftForeArm', leftHand: 'LeftHand',
        rightUpperArm: 'RightArm', rightForearm: 'RightForeArm', rightHand: 'RightHand',
        leftThigh: 'LeftUpLeg', leftShin: 'LeftLeg', leftFoot: 'LeftFoot',
        rightThigh: 'RightUpLeg', rightShin: 'RightLeg', rightFoot: ['RightAnkle', 'RightFoot'],
      }),
      'map.json',
    );
    const b = parseBvh(fixture('cmu-tpose.bvh'), 'cmu-tpose.bvh');
    expect(retargetBvh(b, { map }).poses).toEqual(retargetBvh(b, { map: 'cmu' }).poses);
  });

  it('refuses unknown presets, unknown bodies and maps that miss a required joint', () => {
    const b = parseBvh(fixture('cmu-tpose.bvh'), 'cmu-tpose.bvh');
    expect(() => retargetBvh(b, { map: 'maya' })).toThrow('Burst.BVH: unknown map "maya"');
    expect(() => parseBvhMap('{"pelvis": "Hips", "tail": "Tail"}', 'm.json')).toThrow('Burst.BVH: map m.json: unknown body "tail"');
    expect(() => parseBvhMap('[1]', 'm.json')).toThrow('Burst.BVH: map m.json: expected an object');
    expect(() => retargetBvh(b, { map: 'unreal' })).toThrow(/Burst\.BVH: cmu-tpose\.bvh: map "unreal": body pelvis needs one of the joints "pelvis"/);
  });
});

describe('BVH round trip', () => {
  const roundTrip = (clip: Clip, units: 'cm' | 'm') => bvhToClip(writeBvh(clip, { units }), `${clip.name}.bvh`, { map: 'burst' });

  it('a clip written as BVH and read back is the same clip', async () => {
    const lib = await loadShippedLibrary();
    for (const name of ['humanoid3d_walk', 'humanoid3d_backflip (mirrored)', 'humanoid3d_cartwheel']) {
      const clip = findClip(lib, name)!;
      for (const units of ['cm', 'm'] as const) {
        const back = roundTrip(clip, units);
        expect(back.frameCount).toBe(clip.frameCount);
        expect(back.fps).toBe(clip.fps);
        const d = poseDiff(back.poses, clip.poses, clip.frameCount);
        expect(d.rot, `${name} ${units}`).toBeLessThan(1e-4);
        expect(d.pos, `${name} ${units}`).toBeLessThan(1e-5);
        let body = 0;
        for (let k = 0; k < clip.frameCount * BODY_FRAME_STRIDE; k++) if (k % 7 < 3) body = Math.max(body, Math.abs(back.bodies[k]! - clip.bodies[k]!));
        expect(body, `${name} ${units}`).toBeLessThan(1e-4);
      }
    }
  });

  it('"auto" recognises Burst\'s own export', () => {
    const clip = bvhToClip(writeBvh(makeStill()), 'still.bvh');
    expect(clip.poses[1]).toBeCloseTo(0.9, 5);
  });
});

function makeStill(): Clip {
  const poses = new Float32Array(2 * POSE_STRIDE);
  for (let f = 0; f < 2; f++) {
    poses[f * POSE_STRIDE + 1] = 0.9;
    for (let q = 3; q < POSE_STRIDE; q += 4) poses[f * POSE_STRIDE + q + 3] = 1;
  }
  return { name: 'still', fps: 30, frameCount: 2, mirrored: false, source: '', poses, bodies: new Float32Array(2 * BODY_FRAME_STRIDE) };
}
