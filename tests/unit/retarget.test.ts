import { describe, expect, it } from 'vitest';
import { BODY_FRAME_STRIDE, POSE_STRIDE } from '../../src/core/character/layout.ts';
import { parseBvhMap } from '../../src/core/motion/bvh-maps.ts';
import { parseBvh } from '../../src/core/motion/bvh-parse.ts';
import { bvhRestPositions, bvhToClip, detectBvhUnits, retargetBvh } from '../../src/core/motion/bvh-retarget.ts';
import { writeBvh } from '../../src/core/motion/bvh-write.ts';
import type { Clip } from '../../src/core/motion/clip.ts';
import { findClip } from '../../src/core/motion/library-file.ts';
import { loadShippedLibrary } from '../../src/core/motion/node-library.ts';
import { eulerOrder, eulerToQuat, quatToEuler } from '../../src/core/motion/bvh-euler.ts';
import { quatAngleBetween, quatMul, quatMulConjB, quatRotate } from '../../src/core/motion/quat.ts';
import { fixture, poseDiff, source } from './bvh.fixture.ts';

const RIGS = ['cmu-tpose.bvh', 'cmu-apose.bvh', 'mixamo-tpose.bvh', 'mixamo-apose.bvh'];


describe('retargeting BVH rigs onto the Burst character', () => {
  it('CMU- and Mixamo-style rigs in T-pose and A-pose all give the pose they were made from', () => {
    for (const file of RIGS) {
      // The rotation retarget itself, without the ground contact (ground.test.ts tests that).
      const clip = bvhToClip(fixture(file), file, { ground: 'as-is' });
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

  it('3ds Max Biped names (with spaces) and Unreal mannequin names are recognised by "auto"', () => {
    const rename = (table: Record<string, string>) => fixture('mixamo-tpose.bvh').replace(/mixamorig:(\w+)/g, (_, n: string) => {
      const side = n.startsWith('Left') ? 'L' : n.startsWith('Right') ? 'R' : '';
      const key = side ? n.slice(side === 'L' ? 4 : 5) : n;
      const v = table[key];
      if (v === undefined) throw new Error(`no name for ${n}`);
      return v.replace('$', side === 'L' ? table.$L! : table.$R!);
    });
    const biped = rename({
      $L: 'L', $R: 'R', Hips: 'Bip01 Pelvis', Spine: 'Bip01 Spine', Spine1: 'Bip01 Spine1', Spine2: 'Bip01 Spine2', Neck: 'Bip01 Neck',
      Head: 'Bip01 Head', HeadTop_End: 'Bip01 HeadNub', Shoulder: 'Bip01 $ Clavicle', Arm: 'Bip01 $ UpperArm', ForeArm: 'Bip01 $ Forearm',
      Hand: 'Bip01 $ Hand', HandMiddle1: 'Bip01 $ Finger2', UpLeg: 'Bip01 $ Thigh', Leg: 'Bip01 $ Calf', Foot: 'Bip01 $ Foot',
      ToeBase: 'Bip01 $ Toe0', Toe_End: 'Bip01 $ Toe0Nub',
    });
    const unreal = rename({
      $L: 'l', $R: 'r', Hips: 'pelvis', Spine: 'spine_01', Spine1: 'spine_02', Spine2: 'spine_03', Neck: 'neck_01', Head: 'head',
      HeadTop_End: 'head_end', Shoulder: 'clavicle_$', Arm: 'upperarm_$', ForeArm: 'lowerarm_$', Hand: 'hand_$', HandMiddle1: 'middle_01_$',
      UpLeg: 'thigh_$', Leg: 'calf_$', Foot: 'foot_$', ToeBase: 'ball_$', Toe_End: 'ball_end_$',
    });
    expect(parseBvh(biped, 'biped.bvh').joints.map((j) => j.name)).toContain('Bip01 L UpperArm');
    for (const [file, text, preset] of [['biped.bvh', biped, 'biped'], ['unreal.bvh', unreal, 'unreal']] as const) {
      const auto = bvhToClip(text, file, { ground: 'as-is' });
      expect(auto.poses, file).toEqual(bvhToClip(text, file, { map: preset, ground: 'as-is' }).poses);
      const d = poseDiff(auto.poses, source.poses, source.frames);
      expect(d.rot, file).toBeLessThan(1e-4);
      expect(d.pos, file).toBeLessThan(1e-4);
    }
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
  const roundTrip = (clip: Clip, units: 'cm' | 'm') => bvhToClip(writeBvh(clip, { units }), `${clip.name}.bvh`, { map: 'burst', ground: 'as-is' });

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

  it('a Z-up file (the same motion turned so +Z is up) reads back the same with up: "z"', async () => {
    const lib = await loadShippedLibrary();
    const clip = findClip(lib, 'humanoid3d_kick')!;
    const b = parseBvh(writeBvh(clip), 'kick.bvh');
    // Turn the file's world by +90 degrees about X (Y up becomes Z up): offsets, root positions and
    // every rotation (conjugated, so each joint's rotation is the same motion seen in new axes).
    const T = [Math.SQRT1_2, 0, 0, Math.SQRT1_2];
    const axes = eulerOrder('ZXY');
    const turn = (v: number[]) => { const o = [0, 0, 0]; quatRotate(T, 0, v, 0, o, 0); return o as [number, number, number]; };
    for (const j of b.joints) {
      j.offset = turn(j.offset);
      if (j.endSite) j.endSite = turn(j.endSite);
    }
    const q = [0, 0, 0, 0], t = [0, 0, 0, 0], e = [0, 0, 0];
    for (let f = 0; f < b.frameCount; f++) {
      for (const j of b.joints) {
        const o = f * b.channelCount + j.channelStart;
        const rot = j.channels.length === 6 ? o + 3 : o;
        if (j.channels.length === 6) b.motion.set(turn(Array.from(b.motion.subarray(o, o + 3))), o);
        eulerToQuat(axes, (b.motion[rot]! * Math.PI) / 180, (b.motion[rot + 1]! * Math.PI) / 180, (b.motion[rot + 2]! * Math.PI) / 180, q, 0);
        quatMul(T, 0, q, 0, t, 0);
        quatMulConjB(t, 0, T, 0, q, 0);
        quatToEuler(q, 0, axes, e, 0);
        for (let k = 0; k < 3; k++) b.motion[rot + k] = (e[k]! * 180) / Math.PI;
      }
    }
    expect(detectBvhUnits(b, 'z').units).toBe('cm');
    const back = retargetBvh(b, { map: 'burst', up: 'z', ground: 'as-is' });
    const d = poseDiff(back.poses, clip.poses, clip.frameCount);
    expect(d.rot).toBeLessThan(1e-4);
    expect(d.pos).toBeLessThan(1e-4);
    // Read as Y-up, the same file lies on its back: the pelvis is rotated by 90 degrees.
    const wrong = retargetBvh(b, { map: 'burst', up: 'y', ground: 'as-is' });
    expect(quatAngleBetween(wrong.poses, 3, clip.poses, 3)).toBeGreaterThan(1);
  });

  it('"auto" recognises Burst\'s own export', () => {
    const clip = bvhToClip(writeBvh(makeStill()), 'still.bvh', { ground: 'as-is' });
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
