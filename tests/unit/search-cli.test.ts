import { spawnSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';

const root = fileURLToPath(new URL('../..', import.meta.url));
const burst = (...args: string[]) => spawnSync(process.execPath, ['bin/burst.js', ...args], { cwd: root, encoding: 'utf8', timeout: 120_000 });

describe('burst search (the real command on the shipped library)', () => {
  it('finds the turned, moved, noisy window where it was cut', () => {
    const r = burst('search', '--clip', 'humanoid3d_kick (mirrored)', '--time', '0.8', '--yaw', '-120', '--offset', '2.5,-4', '--noise', '0.01', '--json');
    expect(r.status, r.stderr).toBe(0);
    const out = JSON.parse(r.stdout) as { originalFirst: boolean; matches: { clip: string; clipTime: number; alignment: { yawDeg: number; x: number; z: number } }[] };
    expect(out.originalFirst).toBe(true);
    expect(out.matches[0]!.clip).toBe('humanoid3d_kick (mirrored)');
    expect(out.matches[0]!.clipTime).toBeCloseTo(0.8, 6);
    expect(out.matches[0]!.alignment.yawDeg).toBeCloseTo(-120, -1);
    expect(Math.hypot(out.matches[0]!.alignment.x - 2.5, out.matches[0]!.alignment.z + 4)).toBeLessThan(0.1);
  });

  it('an unknown clip fails with a message naming it', () => {
    const r = burst('search', '--clip', 'no such clip', '--time', '1');
    expect(r.status).not.toBe(0);
    expect(r.stderr).toContain('no clip named "no such clip"');
  });
});
