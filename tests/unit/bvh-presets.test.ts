import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readdirSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it, test } from 'vitest';
import { BODY_NAMES } from '../../src/core/character/layout.ts';
import { chooseBvhMap, resolveBvhMap } from '../../src/core/motion/bvh-maps.ts';
import { parseBvh } from '../../src/core/motion/bvh-parse.ts';
import { retargetBvh } from '../../src/core/motion/bvh-retarget.ts';
import { fixture, poseDiff, source } from './bvh.fixture.ts';

const root = fileURLToPath(new URL('../..', import.meta.url));
const SHARED = join(root, '..', 'shared', 'mocap');


/** The mixamo-tpose fixture with every joint renamed by `table` ("$" in a name: the side). */
const rename = (table: Record<string, string>) => fixture('mixamo-tpose.bvh').replace(/mixamorig:(\w+)/g, (_, n: string) => {
  const side = n.startsWith('Left') ? 'L' : n.startsWith('Right') ? 'R' : '';
  const key = side ? n.slice(side === 'L' ? 4 : 5) : n;
  const v = table[key];
  if (v === undefined) throw new Error(`no name for ${n}`);
  return v.replace('$', side === 'L' ? table.$L! : table.$R!);
});

describe('joint-map presets tried by "auto"', () => {
  it('picks the Biovision/MotionBuilder, Mixamo (bare and three.js-sanitised) and CMU names, and retargets them exactly', () => {
    const biovision = rename({
      $L: 'Left', $R: 'Right', Hips: 'Hips', Spine: 'Waist', Spine1: 'Ab', Spine2: 'Chest', Neck: 'Neck', Head: 'Head', HeadTop_End: 'HeadEnd',
      Shoulder: '$Collar', Arm: '$Shoulder', ForeArm: '$Elbow', Hand: '$Wrist', HandMiddle1: '$Finger', UpLeg: '$Hip', Leg: '$Knee',
      Foot: '$Ankle', ToeBase: '$Toes', Toe_End: '$ToesEnd',
    });
    const bare = fixture('mixamo-tpose.bvh').replaceAll('mixamorig:', '');
    const sanitised = fixture('mixamo-tpose.bvh').replaceAll('mixamorig:', 'mixamorig');
    expect(sanitised).toContain('JOINT mixamorigLeftArm');
    const cases = [
      ['biovision.bvh', biovision, 'biovision'], ['bare.bvh', bare, 'mixamo'], ['sanitised.bvh', sanitised, 'mixamo'],
      ['prefixed.bvh', fixture('mixamo-tpose.bvh'), 'mixamo'], ['cmu.bvh', fixture('cmu-tpose.bvh'), 'cmu'],
    ] as const;
    for (const [file, text, preset] of cases) {
      const bvh = parseBvh(text, file);
      expect(chooseBvhMap(bvh), file).toMatchObject({ name: preset, bodies: 16 });
      const d = poseDiff(retargetBvh(bvh, { ground: 'as-is' }).poses, source.poses, source.frames);
      expect(d.rot, file).toBeLessThan(1e-4);
      expect(d.pos, file).toBeLessThan(1e-4);
    }
  });

  it('maps DeepMimic-style names (pelvis, torso, right_upper_arm, right_lower_arm, ...) onto 15 bodies, forearms included', () => {
    const deepmimic = rename({
      $L: 'left', $R: 'right', Hips: 'pelvis', Spine: 'spine_lower', Spine1: 'spine_mid', Spine2: 'torso', Neck: 'neck', Head: 'head',
      HeadTop_End: 'head_end', Shoulder: '$_clavicle', Arm: '$_upper_arm', ForeArm: '$_lower_arm', Hand: '$_hand', HandMiddle1: '$_fingers',
      UpLeg: '$_thigh', Leg: '$_shin', Foot: '$_foot', ToeBase: '$_toe', Toe_End: '$_toe_end',
    });
    const bvh = parseBvh(deepmimic, 'deepmimic.bvh');
    const chosen = chooseBvhMap(bvh);
    expect(chosen).toMatchObject({ name: 'deepmimic', bodies: 15 });
    const jb = resolveBvhMap(bvh, chosen.map, chosen.name);
    const name = (body: string) => bvh.joints[jb[BODY_NAMES.indexOf(body as never)]!]?.name;
    expect([name('chest'), name('leftForearm'), name('rightForearm'), name('rightShin')]).toEqual(['torso', 'left_lower_arm', 'right_lower_arm', 'right_shin']);
    expect(jb[BODY_NAMES.indexOf('abdomen')]).toBe(-1);
  });
});

/**
 * A synthetic 120 fps capture: the fixture's first frame, swaying by up to 2 degrees (or units) per
 * channel over 60 frames (small steps between frames, as in a real capture), optionally with one
 * frame of zeros (the rest pose: the fixture's T-pose) before it, as CMU's converter adds.
 */
function dense(text: string, restFrame0: boolean): string {
  const bvh = parseBvh(text, 'x.bvh');
  const n = bvh.channelCount;
  const rows: string[] = restFrame0 ? [new Array(n).fill('0').join(' ')] : [];
  for (let f = 0; f < 60; f++) rows.push(Array.from({ length: n }, (_, c) => String(bvh.motion[c]! + 2 * Math.sin(f / 10 + c))).join(' '));
  return `${text.slice(0, text.indexOf('MOTION'))}MOTION\nFrames: ${rows.length}\nFrame Time: ${1 / 120}\n${rows.join('\n')}\n`;
}

describe("a T-pose the exporter added as frame 0 (CMU's conversions)", () => {
  it('is dropped, with a warning naming the file; the captured frames are kept as they were', () => {
    for (const rig of ['cmu-tpose.bvh', 'mixamo-tpose.bvh']) {
      const plain = parseBvh(dense(fixture(rig), false), 'plain.bvh');
      const original = retargetBvh(plain);
      expect(plain.warnings, rig).toEqual([]);
      expect(original.frameCount, rig).toBe(plain.frameCount);
      const bvh = parseBvh(dense(fixture(rig), true), 'tposed.bvh');
      expect(bvh.frameCount).toBe(original.frameCount + 1);
      const clip = retargetBvh(bvh);
      expect(clip.frameCount, rig).toBe(original.frameCount);
      expect(poseDiff(clip.poses, original.poses, original.frameCount).rot, rig).toBeLessThan(1e-6);
      expect(bvh.warnings.join('\n'), rig).toMatch(/tposed\.bvh: frame 0 is far from frame 1 .*dropped/);
      // Kept on request.
      expect(retargetBvh(parseBvh(dense(fixture(rig), true), 't.bvh'), { keepFirstFrame: true }).frameCount).toBe(original.frameCount + 1);
    }
    // The 30 fps fixtures themselves, a fast punch, keep every frame.
    for (const rig of ['cmu-tpose.bvh', 'cmu-apose.bvh', 'mixamo-tpose.bvh', 'mixamo-apose.bvh']) {
      const b = parseBvh(fixture(rig), rig);
      expect(retargetBvh(b).frameCount, rig).toBe(b.frameCount);
      expect(b.warnings, rig).toEqual([]);
    }
  });
});

describe('the shared reaction mocap (../shared/mocap)', () => {
  const files = existsSync(SHARED)
    ? ['cmu', 'reallusion-nc'].flatMap((d) => (existsSync(join(SHARED, d)) ? readdirSync(join(SHARED, d)).filter((f) => f.endsWith('.bvh')).map((f) => join(SHARED, d, f)) : []))
    : [];
  test.skipIf(!existsSync(SHARED))('every file imports with --map auto (needs ../shared/mocap; skipped where it is absent)', () => {
    expect(files.length).toBeGreaterThan(0);
    const out = mkdtempSync(join(tmpdir(), 'burst-shared-'));
    const r = spawnSync(process.execPath, ['bin/burst.js', 'import', ...files, '--out', out, '--map', 'auto', '--no-mirror'], { cwd: root, encoding: 'utf8', timeout: 120_000 });
    expect(r.status, r.stderr).toBe(0);
    for (const f of files) {
      const preset = f.includes('/cmu/') ? 'cmu' : 'deepmimic';
      expect(r.stderr, f).toContain(`${f}: joint map auto: "${preset}"`);
      const frames = parseBvh(readFileSync(f, 'utf8'), f).frameCount;
      const name = f.replace(/^.*\//, '').replace(/\.bvh$/, '');
      // CMU's files lose their converter's T-pose (and say so); the others keep every frame.
      const cmu = f.includes('/cmu/');
      expect(r.stdout, f).toMatch(new RegExp(`^${name}\\t${cmu ? frames - 1 : frames} frames`, 'm'));
      expect(r.stderr.includes(`${f}: frame 0 is far from frame 1`), f).toBe(cmu);
    }
  });
});
