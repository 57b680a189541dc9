import { spawnSync } from 'node:child_process';
import { copyFileSync, mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, test } from 'vitest';

const root = fileURLToPath(new URL('../..', import.meta.url));
const burst = (...args: string[]) => spawnSync(process.execPath, ['bin/burst.js', ...args], { cwd: root, encoding: 'utf8', timeout: 120_000 });

describe('burst respond', () => {
  test('--json prints the resolved scenario, the match, the transition, the timings and the quality', () => {
    const dir = mkdtempSync(join(tmpdir(), 'burst-respond-'));
    const out = join(dir, 'kick.bvh');
    const r = burst('respond', '--attacker', 'humanoid3d_kick', '--recipient', 'humanoid3d_walk', '--hold', '--facing', '45', '--delay', '0.2', '--friction', '0.4', '--json', '--out', out);
    expect(r.status, r.stderr).toBe(0);
    const j = JSON.parse(r.stdout);
    expect(j.contact).toBe(true);
    expect(j.scenario).toMatchObject({ attackerClip: 'humanoid3d_kick', recipientClip: 'humanoid3d_walk', facingDeg: 45, delay: 0.2, friction: 0.4 });
    expect(j.scenario.attackerRootAtImpact).toHaveLength(3);
    expect(j.scenario.distance).toBeGreaterThan(0.3);
    expect(typeof j.match.clip).toBe('string');
    expect(j.match.alternatives.length).toBeGreaterThan(0);
    expect(j.transition.end).toBeCloseTo(j.transition.start + j.match.handoverTime, 9);
    for (const k of ['sim1Ms', 'searchMs', 'sim2Ms', 'blendMs', 'totalMs']) expect(j.timings[k]).toBeGreaterThan(0);
    // The quality figures come back, from the frames: no pop inside the transition, nothing in the ground.
    expect(j.quality.peakJointSpeed).toBeGreaterThan(0);
    expect(j.quality.peakJointSpeed).toBeLessThan(40);
    expect(j.quality.groundPenetrationCm).toBeLessThanOrEqual(2);
    const bvh = readFileSync(out, 'utf8');
    expect(bvh).toMatch(/^HIERARCHY\nROOT scene/);
    expect(bvh).toContain('JOINT attacker_pelvis');
    expect(bvh).toContain(`Frames: ${j.frameCount}`);
  });

  test('an unknown clip exits non-zero and names it', () => {
    const r = burst('respond', '--attacker', 'humanoid3d_headbutt', '--recipient', 'humanoid3d_walk');
    expect(r.status).not.toBe(0);
    expect(r.stderr).toContain('unknown clip "humanoid3d_headbutt"');
  });

  test('a facing that is not a number is refused by name', () => {
    const r = burst('respond', '--attacker', 'humanoid3d_kick', '--recipient', 'humanoid3d_walk', '--facing', 'left');
    expect(r.status).toBe(2);
    expect(r.stderr).toContain('--facing: expected a number, got "left"');
  });

  // A one-clip library imported from a BVH fixture: my_idle, or a clip named as a shipped one.
  const ownLibrary = (clip: string) => {
    const dir = mkdtempSync(join(tmpdir(), 'burst-own-'));
    const bvh = join(dir, `${clip}.bvh`);
    copyFileSync(join(root, 'tests/fixtures/bvh/cmu-tpose.bvh'), bvh);
    const r = burst('import', bvh, '--out', join(dir, 'lib'), '--no-mirror');
    expect(r.status, r.stderr).toBe(0);
    return join(dir, 'lib');
  };

  test('--library DIR adds its clips after the shipped ones, --only replaces them, and a clip name in both is refused naming both', () => {
    const own = ownLibrary('my_idle');
    // The shipped kick strikes the user's own clip: both libraries are there.
    const r = burst('respond', '--library', own, '--attacker', 'humanoid3d_kick', '--recipient', 'my_idle', '--hold', '--json');
    expect(r.status, r.stderr).toBe(0);
    expect(JSON.parse(r.stdout).scenario).toMatchObject({ attackerClip: 'humanoid3d_kick', recipientClip: 'my_idle' });
    const only = burst('respond', '--library', own, '--only', '--attacker', 'humanoid3d_kick', '--recipient', 'my_idle');
    expect(only.status).not.toBe(0);
    expect(only.stderr).toContain('unknown clip "humanoid3d_kick" (the library has 1 clips: "my_idle")');
    expect(burst('respond', '--only', '--attacker', 'humanoid3d_kick', '--recipient', 'my_idle').stderr).toContain('--only needs --library DIR');
    const clash = ownLibrary('humanoid3d_walk');
    const c = burst('respond', '--library', clash, '--attacker', 'humanoid3d_kick', '--recipient', 'humanoid3d_walk');
    expect(c.status).not.toBe(0);
    expect(c.stderr).toContain(`clip "humanoid3d_walk" is in both the shipped library (source pybullet`);
    expect(c.stderr).toContain(`and ${clash} (source BVH humanoid3d_walk.bvh)`);
  });

  test('--attacker-time and --recipient-time start the clips there; a negative or non-decimal time is refused by name', () => {
    const r = burst('respond', '--attacker', 'humanoid3d_kick', '--recipient', 'humanoid3d_walk', '--hold', '--recipient-time', '0.5', '--attacker-time', '0.1', '--json');
    expect(r.status, r.stderr).toBe(0);
    const s = JSON.parse(r.stdout).scenario;
    expect(s.recipientStart).toBe(0.5);
    // The scene may start the attacker later (never earlier) so that nothing touches before the strike.
    expect(s.attackerStart).toBeGreaterThanOrEqual(0.1);
    const d = burst('respond', '--attacker', 'humanoid3d_kick', '--recipient', 'humanoid3d_walk', '--hold', '--json');
    expect(JSON.parse(d.stdout).scenario.recipientStart).toBe(0);
    const neg = burst('respond', '--attacker', 'humanoid3d_kick', '--recipient', 'humanoid3d_walk', '--recipient-time', '-1');
    expect(neg.status).toBe(2);
    expect(neg.stderr).toContain('--recipient-time: expected seconds into the clip, 0 or more, got -1');
    const hex = burst('respond', '--attacker', 'humanoid3d_kick', '--recipient', 'humanoid3d_walk', '--attacker-time', '0x1');
    expect(hex.status).toBe(2);
    expect(hex.stderr).toContain('--attacker-time: expected a number, got "0x1"');
  });
});
