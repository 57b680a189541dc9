import { mkdtempSync, readFileSync, readdirSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterEach, describe, expect, it, vi } from 'vitest';
import importCommand from '../../src/cli/commands/import.ts';
import libraryCommand, { listClips } from '../../src/cli/commands/library.ts';

const fixture = (name: string) => new URL(`../fixtures/bvh/${name}`, import.meta.url).pathname;

function quiet() {
  const out: string[] = [];
  vi.spyOn(console, 'log').mockImplementation((...a: unknown[]) => void out.push(a.join(' ')));
  vi.spyOn(console, 'error').mockImplementation(() => undefined);
  return out;
}
afterEach(() => vi.restoreAllMocks());

describe('burst import and burst library', () => {
  it('imports BVH files with mirrors into DIR and lists them', async () => {
    quiet();
    const dir = mkdtempSync(join(tmpdir(), 'burst-import-'));
    expect(await importCommand.run([fixture('cmu-tpose.bvh'), fixture('mixamo-apose.bvh'), '--out', dir, '--name', 'mocap'])).toBe(0);
    expect(readdirSync(dir)).toEqual(['mocap.burstlib']);
    const clips = listClips(dir);
    expect(clips.map((c) => [c.name, c.frames, c.fps, c.mirrored])).toEqual([
      ['cmu-tpose', 20, 15, false], ['cmu-tpose (mirrored)', 20, 15, true],
      ['mixamo-apose', 20, 15, false], ['mixamo-apose (mirrored)', 20, 15, true],
    ]);
    expect(clips[0]!.duration).toBeCloseTo(19 / 15, 6);
    expect(clips[0]!.source).toBe('BVH cmu-tpose.bvh');
  });

  it('--json lists name, frames, fps, duration, mirrored and source; without DIR, the shipped library', async () => {
    const out = quiet();
    expect(await libraryCommand.run(['--json'])).toBe(0);
    const list = JSON.parse(out.join('\n')) as { name: string; frames: number; fps: number; duration: number; mirrored: boolean; source: string }[];
    expect(list.length).toBe(40);
    const walk = list.find((c) => c.name === 'humanoid3d_walk')!;
    expect(walk).toMatchObject({ frames: 39, fps: 30, mirrored: false });
    expect(walk.duration).toBeCloseTo(38 / 30, 6);
    expect(walk.source).toContain('humanoid3d_walk.txt');
  });

  it('a malformed file is refused and leaves the library directory untouched', async () => {
    quiet();
    const dir = mkdtempSync(join(tmpdir(), 'burst-import-'));
    await importCommand.run([fixture('cmu-tpose.bvh'), '--out', dir, '--name', 'first']);
    const before = readFileSync(join(dir, 'first.burstlib'));
    const bad = join(dir, 'bad.bvh');
    const lines = readFileSync(fixture('mixamo-tpose.bvh'), 'utf8').split('\n');
    const at = lines.findIndex((l) => l.startsWith('Frame Time')) + 3;
    lines[at - 1] = lines[at - 1]!.split(' ').slice(1).join(' ');
    writeFileSync(bad, lines.join('\n'));
    await expect(importCommand.run([fixture('mixamo-apose.bvh'), bad, '--out', dir, '--name', 'second'])).rejects.toThrow(
      new RegExp(`Burst\\.BVH: .*bad\\.bvh: line ${at}: expected \\d+ values, got \\d+`),
    );
    expect(readdirSync(dir).sort()).toEqual(['bad.bvh', 'first.burstlib']);
    expect(readFileSync(join(dir, 'first.burstlib')).equals(before)).toBe(true);
    expect(listClips(dir).map((c) => c.name)).toEqual(['cmu-tpose', 'cmu-tpose (mirrored)']);
  });

  it('refuses clip names already in the directory, and an existing file without --force', async () => {
    quiet();
    const dir = mkdtempSync(join(tmpdir(), 'burst-import-'));
    await importCommand.run([fixture('cmu-tpose.bvh'), '--out', dir, '--name', 'a', '--no-mirror']);
    await expect(importCommand.run([fixture('cmu-tpose.bvh'), '--out', dir, '--name', 'b'])).rejects.toThrow('clip "cmu-tpose" is already in');
    await expect(importCommand.run([fixture('cmu-apose.bvh'), '--out', dir, '--name', 'a'])).rejects.toThrow('exists (pass --force');
    expect(await importCommand.run([fixture('cmu-apose.bvh'), '--out', dir, '--name', 'a', '--force', '--fps', '30'])).toBe(0);
    const clips = listClips(dir);
    expect(clips.map((c) => [c.name, c.fps, c.frames])).toEqual([['cmu-apose', 30, 39], ['cmu-apose (mirrored)', 30, 39]]);
  });

  it('refuses bad flags with a CliError naming them', async () => {
    quiet();
    await expect(importCommand.run([fixture('cmu-tpose.bvh')])).rejects.toThrow('--out DIR is required');
    await expect(importCommand.run([fixture('cmu-tpose.bvh'), '--out', '/tmp/x', '--units', 'furlongs'])).rejects.toThrow('--units: expected auto, m, cm, mm, in, got "furlongs"');
    await expect(libraryCommand.run(['/no/such/dir'])).rejects.toThrow('/no/such/dir: no such file or directory');
  });
});
