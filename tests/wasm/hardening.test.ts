/**
 * Issue 13, item 13: a divergence warning is as deterministic as the frames. The module's step
 * error names a character by its handle, which grows as passes add and free characters; a pass's
 * record names it by its role instead.
 */
import { afterEach, describe, expect, it } from 'vitest';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import { POSE_STRIDE, VEL_ROOT_LIN, VEL_STRIDE } from '../../src/core/character/layout.ts';
import { nameCharacters, type World } from '../../src/core/physics/world.ts';
import { jointTargetsOf, runPass, SIM_DT, type PassSpec } from '../../src/core/response/passes.ts';
import { loadShippedLibrary } from '../../src/core/motion/node-library.ts';
import { samplePose } from '../../src/core/motion/sample.ts';
import { computeImpulseResponse } from '../../src/core/response/impulse.ts';
import { LocalPhysics, LocalSearch } from '../../src/core/response/local.ts';
import { physics } from './load.ts';
import { restPose, standingHeight } from './scene.ts';

let world: World | null = null;
afterEach(() => {
  world?.free();
  world = null;
});

/** A standing recipient given an absurd impulse: 80 m/s, past the world's 50 m/s bound. */
function divergentSpec(withAttacker: boolean): PassSpec {
  const pose = Float32Array.from(restPose(standingHeight(HUMANOID) + 0.001));
  const vel = new Float32Array(VEL_STRIDE);
  const character = { pose, vel, kp: 600, kv: 50, targets: jointTargetsOf(pose, 1), passiveTicks: 0 };
  const far = Float32Array.from(restPose(standingHeight(HUMANOID) + 0.001, 0, 5));
  return {
    frames: 20,
    friction: 0.5,
    recipient: character,
    attacker: withAttacker ? { ...character, pose: far, targets: jointTargetsOf(far, 1) } : null,
    impulse: { body: 0, point: [0, 1.07, 0], impulse: [0, 62 * 80, 0] },
  };
}

describe('13. divergence warnings name the character by its role', () => {
  it('two divergent passes give identical messages that name no handle', async () => {
    const p = await physics();
    world = p.createWorld({ dt: SIM_DT, maxLinearSpeed: 50 });
    const messages: string[] = [];
    for (let i = 0; i < 3; i++) {
      // Characters made in between move the handles on, as a responder's earlier passes do.
      for (let k = 0; k <= i; k++) world.addCharacter(HUMANOID).free();
      const rec = runPass(world, HUMANOID, divergentSpec(i === 1));
      expect(rec.diverged).not.toBeNull();
      messages.push(rec.diverged!);
      // The frames after the divergence hold the last good one: finite, as before.
      expect(rec.recipientPoses.every(Number.isFinite)).toBe(true);
      expect(rec.recipientPoses.length).toBe(20 * POSE_STRIDE);
    }
    expect(messages[1]).toBe(messages[0]);
    expect(messages[2]).toBe(messages[0]);
    expect(messages[0]).toMatch(/^Burst\.Physics: World\.step: bw_world_step: substep \d+: the recipient: root speed 8\d\.\d+ m\/s is past the bound 50 m\/s \(at 0\.0000 s into the pass\)$/);
    for (const m of messages) expect(m).not.toMatch(/character \d/);
  });

  it('an attacker that diverges is named as the attacker', async () => {
    const p = await physics();
    world = p.createWorld({ dt: SIM_DT, maxLinearSpeed: 50 });
    const spec = divergentSpec(true);
    delete spec.impulse;
    const vel = new Float32Array(VEL_STRIDE);
    vel[VEL_ROOT_LIN + 1] = 80;
    spec.attacker = { ...spec.attacker!, vel };
    const rec = runPass(world, HUMANOID, spec);
    expect(rec.diverged).toMatch(/^Burst\.Physics: World\.step: bw_world_step: substep \d+: the attacker: root speed \d+\.\d+ m\/s is past the bound 50 m\/s/);
  });

  it('two responses to an absurd hit give identical warnings, naming the recipient', async () => {
    const library = await loadShippedLibrary();
    const local = new LocalPhysics(await physics(), HUMANOID);
    try {
      const search = new LocalSearch(library, HUMANOID);
      const ctx = { character: HUMANOID, library, physics: local, search, searchWindowFrames: search.database.windowFrames, searchRate: search.database.rate };
      const clip = library.clips.find((c) => c.name === 'humanoid3d_walk')!;
      const pose = new Float32Array(POSE_STRIDE);
      samplePose(clip, 0.5, pose);
      const hit = { pose, velocity: new Float32Array(VEL_STRIDE), recipientClip: clip.name, recipientTime: 0.5, body: 0, point: [pose[0]!, pose[1]!, pose[2]!] as [number, number, number], impulse: [0, 0, 62 * 500] as [number, number, number] };
      const a = await computeImpulseResponse(ctx, hit);
      const b = await computeImpulseResponse(ctx, hit);
      expect(a.warnings.some((w) => w.includes('diverged'))).toBe(true);
      expect(b.warnings).toEqual(a.warnings);
      for (const w of a.warnings) expect(w).not.toMatch(/character \d/);
      expect(a.warnings.join('\n')).toContain('the recipient');
    } finally {
      local.free();
    }
  });

  it('nameCharacters replaces each known handle and hides unknown ones', () => {
    const names = new Map([[7, 'the recipient'], [9, 'the attacker']]);
    expect(nameCharacters('bw_world_step: substep 3: character 9: root speed 81 m/s', names)).toBe('bw_world_step: substep 3: the attacker: root speed 81 m/s');
    expect(nameCharacters('substep 0: character 7: joint 4 angular speed 600 rad/s (on body 2)', names)).toBe('substep 0: the recipient: joint 4 angular speed 600 rad/s (on body 2)');
    expect(nameCharacters('substep 0: character 123: root position is not finite', names)).toBe('substep 0: a character: root position is not finite');
  });
});
