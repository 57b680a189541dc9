/**
 * `burst import FILE.glb`: the animations of a glTF file become clips through burst/three (the
 * same name maps and rest alignment as everywhere), mirrored by default like BVH clips. The rig
 * fixture's "Walk" is the shipped walk keyed on its skeleton, so the clip read back must be it.
 */
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterEach, expect, it, vi } from 'vitest';
import importCommand from '../../src/cli/commands/import.ts';
import { POSE_STRIDE } from '../../src/core/character/layout.ts';
import { loadShippedLibrary, readLibraryFile } from '../../src/core/motion/node-library.ts';
import { quatAngleBetween } from '../../src/core/motion/quat.ts';
import { FIXTURE } from '../fixtures/rig/make-rig-fixture.ts';

const dirs: string[] = [];
afterEach(() => {
  vi.restoreAllMocks();
  for (const d of dirs.splice(0)) rmSync(d, { recursive: true, force: true });
});

it('imports a GLB\'s animation as FILE/ANIMATION and its mirror; the clip is the walk it was keyed from', async () => {
  const dir = mkdtempSync(join(tmpdir(), 'burst-gltf-'));
  dirs.push(dir);
  const log = vi.spyOn(console, 'log').mockImplementation(() => undefined);
  const err = vi.spyOn(console, 'error').mockImplementation(() => undefined);
  expect(await importCommand.run([FIXTURE, '--out', dir])).toBe(0);
  expect(err.mock.calls.flat().join('\n')).toMatch(/mixamo-apose\.glb: 1 animation \(Walk\)/);
  expect(log.mock.calls.flat().join('\n')).toMatch(/mixamo-apose\/Walk\t39 frames\t30 fps/);
  const lib = readLibraryFile(join(dir, 'mixamo-apose.burstlib'));
  expect(lib.clips.map((c) => [c.name, c.mirrored])).toEqual([['mixamo-apose/Walk', false], ['mixamo-apose/Walk (mirrored)', true]]);
  const walk = (await loadShippedLibrary()).clips.find((c) => c.name === 'humanoid3d_walk')!;
  const got = lib.clips[0]!;
  expect(got.frameCount).toBe(walk.frameCount);
  for (let k = 0; k < walk.frameCount; k++) {
    const o = k * POSE_STRIDE;
    expect(Math.abs(got.poses[o + 1]! - walk.poses[o + 1]!)).toBeLessThan(1e-4);
    expect(Math.abs(got.poses[o]! - got.poses[0]! - (walk.poses[o]! - walk.poses[0]!))).toBeLessThan(1e-4);
    for (let q = 3; q < POSE_STRIDE; q += 4) expect(quatAngleBetween(got.poses, o + q, walk.poses, o + q)).toBeLessThan(2e-3);
  }
});

it('names a glTF file without animations, and one that is not glTF', async () => {
  const dir = mkdtempSync(join(tmpdir(), 'burst-gltf-'));
  dirs.push(dir);
  vi.spyOn(console, 'error').mockImplementation(() => undefined);
  const empty = join(dir, 'empty.gltf');
  writeFileSync(empty, JSON.stringify({ asset: { version: '2.0' }, scenes: [{ nodes: [] }], scene: 0 }));
  await expect(importCommand.run([empty, '--out', dir])).rejects.toThrow(/empty\.gltf: no animations/);
  const junk = join(dir, 'junk.glb');
  writeFileSync(junk, 'not a model');
  await expect(importCommand.run([junk, '--out', dir])).rejects.toThrow(/^Burst\.Three: .*junk\.glb: neither a GLB nor glTF JSON/);
});
