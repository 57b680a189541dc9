/**
 * The package's public face: the main entry's exact list of names (what a game needs) and
 * burst/advanced holding every other name the entry once had, the layout strides as literal types
 * equal to the sums they stand for, the types a game needs exported, errors typed with a code and
 * their messages unchanged, and package.json's entries (burst/advanced and burst/three built and
 * typed, three an optional peer, sideEffects, the licence files).
 */
import { readFileSync } from 'node:fs';
import { Group } from 'three';
import { describe, expect, it } from 'vitest';
import * as main from '../../src/index.ts';
import {
  BODY_FRAME_STRIDE, BODY_STRIDE, BurstError, createResponder, POSE_JOINT_ROT, POSE_STRIDE, VEL_STRIDE,
  type CostBreakdown, type HandBack, type MatchFilter, type SearchOptions, type Segment, type SpliceQuality, type Track,
} from '../../src/index.ts';
import * as advanced from '../../src/advanced.ts';
import { BODY_COUNT, JOINT_COUNT, VEL_JOINT } from '../../src/advanced.ts';
import libConfig from '../../vite.lib.config.ts';
import { BurstRig } from '../../src/three/index.ts';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import type { CharacterDefinition, Vec3 } from '../../src/core/character/types.ts';
import { loadShippedLibrary } from '../../src/core/motion/node-library.ts';
import { libraryGroundOffset } from '../../src/core/response/proportions.ts';

/** The main entry's runtime names: what a game needs. Change this list on purpose only. */
const MAIN_NAMES = [
  // the responder and its results
  'createResponder', 'Responder', 'SEGMENT', 'DEFAULT_RESPONSE_OPTIONS', 'BurstError', 'asBurstError',
  // the character and the layout of a result's frames
  'HUMANOID', 'BODY_NAMES', 'JOINT_NAMES', 'POSE_STRIDE', 'POSE_ROOT_POS', 'POSE_ROOT_ROT', 'POSE_JOINT_ROT', 'VEL_STRIDE',
  'BODY_STRIDE', 'BODY_FRAME_STRIDE', 'computeBodyTransforms', 'samplePose',
  // the motion library and your own BVH
  'fetchLibrary', 'parseLibrary', 'mergeLibraries', 'parseBvh', 'retargetBvh',
  // a result, out
  'summarizeResult', 'writeResultBvh',
];

/** The names the main entry had before burst/advanced (87 with MAIN_NAMES): every one is in burst/advanced. */
const MOVED_NAMES = [
  'BODY_COUNT', 'BODY_PARENT', 'JOINT_COUNT', 'MIRROR_BODY', 'SUPPORT_BODIES', 'VEL_ROOT_LIN', 'VEL_ROOT_ANG', 'VEL_JOINT',
  'HUMANOID_STANDING_ROOT_HEIGHT', 'FELL_PELVIS_HEIGHT',
  'centreOfMass', 'bodyTransformsOf', 'clipDuration', 'interpolatePoses', 'samplePoseVelocity', 'poseVelocity',
  'makeClip', 'mirrorClip', 'resampleClip', 'MIRRORED_SUFFIX', 'MIRROR_JOINT',
  'quatAngleBetween', 'quatConjugate', 'quatFromAxisAngle', 'quatFromBasis', 'quatFromUnitVectors', 'quatMul', 'quatMulConjA',
  'quatMulConjB', 'quatNormalize', 'quatRotate', 'quatSlerp', 'quatSlerpArc', 'quatToRotationVector',
  'serializeLibrary', 'findClip', 'LIBRARY_MAGIC', 'LIBRARY_VERSION', 'LIBRARY_EXTENSION',
  'SHIPPED_LIBRARY_FILE', 'SHIPPED_LIBRARY_PUBLIC_PATH', 'SHIPPED_LIBRARY_URL',
  'CHANNEL_NAMES', 'BVH_PRESETS', 'chooseBvhMap', 'parseBvhMap', 'resolveBvhMap', 'REQUIRED_BODIES',
  'bvhToClip', 'detectBvhUnits', 'bvhRestPositions', 'bvhRestAlignment', 'BVH_UNITS', 'writeBvh',
  'convertDeepMimicFrame', 'deepMimicToBurst', 'parseDeepMimic', 'DEEPMIMIC_FRAME_LENGTH',
  'loadPhysics', 'Physics', 'World', 'Character',
];

describe('entries', () => {
  it('the main entry exports exactly the game API', () => {
    expect(Object.keys(main).sort()).toEqual([...MAIN_NAMES].sort());
    expect(MAIN_NAMES.length).toBe(25);
  });

  it('burst/advanced has every name the main entry gave up, and none that the main entry has', () => {
    expect(MOVED_NAMES.length + MAIN_NAMES.length).toBe(87);
    for (const name of MOVED_NAMES) expect(advanced, name).toHaveProperty(name);
    expect(Object.keys(advanced).filter((k) => k in main)).toEqual([]);
    expect(Object.keys(advanced).sort()).toEqual([...MOVED_NAMES].sort());
  });

  it('burst/advanced is built, typed and exported by the package', () => {
    const pkg = JSON.parse(readFileSync(new URL('../../package.json', import.meta.url), 'utf8')) as { exports: Record<string, unknown> };
    expect(pkg.exports['./advanced']).toEqual({ types: './dist/lib/advanced.d.ts', default: './dist/lib/advanced.js' });
    const lib = (libConfig as { build: { lib: { entry: Record<string, string> } } }).build.lib;
    expect(lib.entry.advanced).toBe('src/advanced.ts');
    const tsLib = JSON.parse(readFileSync(new URL('../../tsconfig.lib.json', import.meta.url), 'utf8')) as { files: string[] };
    expect(tsLib.files).toContain('src/advanced.ts');
  });
});

describe('layout strides', () => {
  it('are literal types, equal to the sums they stand for', () => {
    const pose: 67 = POSE_STRIDE, vel: 51 = VEL_STRIDE, frame: 112 = BODY_FRAME_STRIDE;
    expect(pose).toBe(POSE_JOINT_ROT + 4 * JOINT_COUNT);
    expect(vel).toBe(VEL_JOINT + 3 * JOINT_COUNT);
    expect(frame).toBe(BODY_STRIDE * BODY_COUNT);
  });
});

describe('exported types', () => {
  it('name what a game handles', () => {
    // Compile-time: each type is exported and has the shape a game relies on.
    const seg: Segment = 2;
    const track: Pick<Track, 'poses'> = { poses: new Float32Array(POSE_STRIDE) };
    const splice: SpliceQuality = { poseDeg: null, rootVelocityJump: null, jointSpeedJump: null };
    const cost: CostBreakdown = { legs: { position: 1, orientation: 2 } };
    const search: Partial<SearchOptions> = { earliest: 0.2, latest: 0.8 };
    const filter: MatchFilter = { clips: (c) => !c.mirrored, mirrored: false };
    const hand: Pick<HandBack, 'clip' | 'clipTime'> = { clip: 'humanoid3d_walk', clipTime: 0.5 };
    expect([seg, track.poses.length, splice.poseDeg, cost.legs!.orientation, search.latest, filter.mirrored, hand.clipTime]).toEqual([2, 67, null, 2, 0.8, false, 0.5]);
  });
});

describe('typed errors', () => {
  it('a refused responder config and a refused call are BurstErrors with a code; the messages stay as they were', async () => {
    let thrown: unknown;
    try {
      createResponder({ library: null as never, mode: 'in-process' });
    } catch (e) {
      thrown = e;
    }
    expect(thrown).toBeInstanceOf(BurstError);
    expect(thrown).toBeInstanceOf(Error);
    expect((thrown as BurstError).code).toBe('Burst.Respond');
    expect((thrown as Error).message).toMatch(/^Burst\.Respond: library: expected a MotionLibrary/);
    expect(String(thrown)).toMatch(/^Error: Burst\.Respond: library:/);

    const responder = createResponder({ library: { clips: [] }, mode: 'in-process' });
    try {
      const r = await responder.respond(null as never).then(() => null, (e: unknown) => e);
      expect(r).toBeInstanceOf(BurstError);
      expect((r as BurstError).code).toBe('Burst.Respond');
      expect((r as Error).message).toMatch(/^Burst\.Respond: respond: expected a Scenario/);
    } finally {
      responder.free();
    }
    expect(() => new BurstRig(new Group())).toThrow(BurstError);
    try {
      new BurstRig(new Group());
    } catch (e) {
      expect((e as BurstError).code).toBe('Burst.Three');
    }
  });
});

describe('package.json', () => {
  const pkg = JSON.parse(readFileSync(new URL('../../package.json', import.meta.url), 'utf8')) as Record<string, any>;
  it('burst/three is an entry of its own, three an optional peer and no dependency', () => {
    expect(pkg.exports['./three']).toEqual({ types: './dist/lib/three/index.d.ts', default: './dist/lib/three.js' });
    expect(pkg.peerDependencies.three).toBeDefined();
    expect(pkg.peerDependenciesMeta.three.optional).toBe(true);
    expect(Object.keys(pkg.dependencies ?? {})).not.toContain('three');
  });

  it('states its side effects (the two workers only) and ships the licence and the third-party notices', () => {
    expect(pkg.sideEffects).toEqual(['./dist/lib/physics.worker.js', './dist/lib/search.worker.js']);
    expect(pkg.files).toContain('LICENSE');
    expect(pkg.files).toContain('THIRD-PARTY-NOTICES.md');
    const notices = readFileSync(new URL('../../THIRD-PARTY-NOTICES.md', import.meta.url), 'utf8');
    for (const s of ['Bullet Physics SDK', 'zlib', 'pybullet 3.2.7', 'DeepMimic', 'MIT License']) expect(notices).toContain(s);
    expect(readFileSync(new URL('../../LICENSE', import.meta.url), 'utf8')).toContain("This software is provided 'as-is'");
  });
});

describe('a character of its own', () => {
  /** HUMANOID with every length times k. */
  const scaled = (k: number): CharacterDefinition => ({
    ...HUMANOID,
    name: `HUMANOID x ${k}`,
    bodies: HUMANOID.bodies.map((b) => ({
      ...b,
      jointOffset: b.jointOffset.map((v) => v * k) as Vec3,
      com: b.com.map((v) => v * k) as Vec3,
      shape: b.shape.kind === 'box'
        ? { ...b.shape, center: b.shape.center.map((v) => v * k) as Vec3, halfExtents: b.shape.halfExtents.map((v) => v * k) as Vec3 }
        : { ...b.shape, center: b.shape.center.map((v) => v * k) as Vec3, radius: b.shape.radius * k, halfLength: b.shape.halfLength * k },
    })),
  });

  it('is refused, with how deep it would sink and what to do, when the library was recorded for other proportions', async () => {
    const library = await loadShippedLibrary();
    expect(Math.abs(libraryGroundOffset(HUMANOID, library))).toBeLessThan(0.02);
    // 1.8 m instead of 1.62 m: the feet go 9 to 10 cm into the ground.
    const tall = scaled(1.8 / 1.62);
    expect(libraryGroundOffset(tall, library)).toBeLessThan(-0.06);
    let thrown: unknown;
    try {
      createResponder({ library, character: tall, mode: 'in-process' });
    } catch (e) {
      thrown = e;
    }
    expect(thrown).toBeInstanceOf(BurstError);
    expect((thrown as BurstError).code).toBe('Burst.Respond');
    expect((thrown as Error).message).toMatch(/^Burst\.Respond: character: "HUMANOID x 1\.1+\d*" playing the library's clips has its lowest point \d+\.\d cm below the ground .* Retarget them onto this character/);
    // The same proportions in another object pass.
    const same = createResponder({ library, character: scaled(1), mode: 'in-process' });
    same.free();
  });
});
