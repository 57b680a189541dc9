import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync } from 'node:fs';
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
});
