/**
 * The package's public face: the layout strides as literal types equal to the sums they stand
 * for, the types a game needs exported, errors typed with a code and their messages unchanged,
 * and package.json's entries (burst/three with three as an optional peer, sideEffects, the
 * licence files).
 */
import { readFileSync } from 'node:fs';
import { Group } from 'three';
import { describe, expect, it } from 'vitest';
import {
  BODY_COUNT, BODY_FRAME_STRIDE, BODY_STRIDE, BurstError, createResponder, JOINT_COUNT, POSE_JOINT_ROT, POSE_STRIDE, VEL_JOINT, VEL_STRIDE,
  type CostBreakdown, type HandBack, type MatchFilter, type SearchOptions, type Segment, type SpliceQuality, type Track,
} from '../../src/index.ts';
import { BurstRig } from '../../src/three/index.ts';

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
