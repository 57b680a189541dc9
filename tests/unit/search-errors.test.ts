import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, describe, expect, it, vi } from 'vitest';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import { BODY_FRAME_STRIDE } from '../../src/core/character/layout.ts';
import { writeLibraryFile } from '../../src/core/motion/node-library.ts';
import { buildSearchDatabase } from '../../src/core/search/database.ts';
import { makeProbe } from '../../src/core/search/probe.ts';
import { MotionSearcher } from '../../src/core/search/search.ts';
import searchCommand from '../../src/cli/commands/search.ts';
import { syntheticClip, syntheticLibrary } from './search.fixture.ts';

describe('search errors: the library', () => {
  it('an empty library', () => {
    expect(() => buildSearchDatabase({ clips: [] }, HUMANOID)).toThrow('Burst.Search: library: empty (no clips)');
  });
  it('a library with no clip as long as a window', () => {
    const short = syntheticClip('short', { seconds: 0.2, fps: 30, seed: 1 });
    expect(() => buildSearchDatabase({ clips: [short] }, HUMANOID)).toThrow(
      'Burst.Search: library: no clip is as long as one window (10 frames at 30 Hz = 0.300 s)',
    );
  });
  it('a NaN in a clip, with its clip, frame and body', () => {
    const lib = syntheticLibrary(2, 3);
    lib.clips[1]!.bodies[4 * BODY_FRAME_STRIDE + 3 * 7 + 1] = NaN;
    expect(() => buildSearchDatabase(lib, HUMANOID)).toThrow('Burst.Search: library: clip 1 "synthetic_1": frame 4, body 3: NaN is not a finite number');
  });
  it('a clip whose bodies do not match its frame count, and duplicate names', () => {
    const lib = syntheticLibrary(2, 3);
    lib.clips[0] = { ...lib.clips[0]!, frameCount: lib.clips[0]!.frameCount + 1 };
    expect(() => buildSearchDatabase(lib, HUMANOID)).toThrow(/clip 0 "synthetic_0": bodies: expected \d+ \* 112 = \d+ floats, got \d+/);
    const dup = syntheticLibrary(2, 3);
    dup.clips[1] = { ...dup.clips[1]!, name: 'synthetic_0' };
    expect(() => buildSearchDatabase(dup, HUMANOID)).toThrow('clip 1 "synthetic_0": the name is used twice');
  });
});

describe('search errors: the query', () => {
  const db = buildSearchDatabase(syntheticLibrary(2, 4), HUMANOID);
  const s = new MotionSearcher(db);
  const q = syntheticClip('q', { seconds: 1.5, fps: 30, seed: 9 }).bodies;
  it('a query shorter than the last hand-over plus a window says how long it must be', () => {
    expect(() => s.search({ bodies: q.subarray(0, 30 * BODY_FRAME_STRIDE), rate: 30 })).toThrow(
      'Burst.Search: query: the trajectory is too short: 30 frames at 30 Hz (0.967 s after the impact); the last hand-over (1.000 s) plus a 10-frame window needs 40 frames (1.300 s)',
    );
  });
  it('NaN in a query, with its frame and body', () => {
    const bad = q.slice();
    bad[7 * BODY_FRAME_STRIDE + 15 * 7 + 2] = NaN;
    expect(() => s.search({ bodies: bad, rate: 30 })).toThrow('Burst.Search: query: frame 7, body 15 (leftFoot): NaN is not a finite number');
  });
  it('a ragged query, a bad rate, bad options and bad weights', () => {
    expect(() => s.search({ bodies: q.subarray(0, 1000), rate: 30 })).toThrow('expected a whole number of frames of 112 floats, got 1000 floats');
    expect(() => s.search({ bodies: q, rate: 0 })).toThrow('Burst.Search: query: rate must be > 0 Hz, got 0');
    expect(() => s.search({ bodies: q, rate: 30 }, { earliest: 0.8, latest: 0.5 })).toThrow('the earliest hand-over (0.800 s) is after the latest (0.500 s)');
    expect(() => s.search({ bodies: q, rate: 30, contactEndTime: -1 })).toThrow('contactEndTime must be a finite number >= 0 s, got -1');
    expect(() => s.search({ bodies: q, rate: 30 }, { weights: { position: [1, 2, 3] } })).toThrow('Burst.Search: weights: position: expected 16 values, got 3');
    expect(() => s.search({ bodies: q, rate: 30 }, { weights: { window: [1, 1] } })).toThrow("window: expected 10 values (the database's window), got 2");
    expect(() => s.search({ bodies: q, rate: 30 }, { weights: { supportPosition: -1 } })).toThrow('supportPosition: expected a finite number >= 0, got -1');
  });
  it('a bad query leaves the searcher working', () => {
    expect(() => s.search({ bodies: q.subarray(0, 10 * BODY_FRAME_STRIDE), rate: 30 })).toThrow();
    expect(s.search({ bodies: q, rate: 30 }).best.distance).toBeGreaterThan(0);
  });
});

describe('burst search', () => {
  const dir = mkdtempSync(join(tmpdir(), 'burst-search-'));
  afterAll(() => rmSync(dir, { recursive: true, force: true }));
  const libFile = join(dir, 'lib.burstlib');
  writeLibraryFile(libFile, syntheticLibrary(3, 5, 3));

  async function run(...args: string[]): Promise<string> {
    const out: string[] = [];
    const spy = vi.spyOn(console, 'log').mockImplementation((...a: unknown[]) => void out.push(a.join(' ')));
    try {
      const code = await searchCommand.run(args);
      expect(code).toBe(0);
    } finally {
      spy.mockRestore();
    }
    return out.join('\n');
  }

  it('finds the original clip and time first, and the move it was given', async () => {
    const text = await run('--library', libFile, '--clip', 'synthetic_1', '--time', '1', '--yaw', '40', '--offset', '2,-1', '--noise', '0.005', '--json');
    const r = JSON.parse(text) as { originalFirst: boolean; matches: { clip: string; clipTime: number; alignment: { yawDeg: number; x: number; z: number } }[] };
    expect(r.originalFirst).toBe(true);
    expect(r.matches[0]!.clip).toBe('synthetic_1');
    expect(r.matches[0]!.clipTime).toBeCloseTo(1, 9);
    expect(r.matches[0]!.alignment.yawDeg).toBeCloseTo(40, 0);
    expect(r.matches[0]!.alignment.x).toBeCloseTo(2, 1);
    expect(r.matches[0]!.alignment.z).toBeCloseTo(-1, 1);
    expect(r.matches.length).toBe(5);
  });

  it('is deterministic for a seed and prints a table', async () => {
    const a = await run('--library', libFile, '--clip', 'synthetic_2', '--time', '0.5', '--noise', '0.05', '--seed', '3');
    const b = await run('--library', libFile, '--clip', 'synthetic_2', '--time', '0.5', '--noise', '0.05', '--seed', '3');
    const strip = (t: string) => t.replace(/\(built in \d+ ms\); search [\d.]+ ms/, '');
    expect(strip(a)).toBe(strip(b));
    expect(a).toMatch(/^1 {2}synthetic_2 +0\.500 /m);
    expect(a).toContain('came first');
    const c = await run('--library', libFile, '--clip', 'synthetic_2', '--time', '0.5', '--noise', '0.05', '--seed', '4');
    expect(strip(c)).not.toBe(strip(a));
  });

  it('bad input: unknown clip, time past the end, NaN, bad offset, empty library', async () => {
    await expect(searchCommand.run(['--library', libFile, '--clip', 'nope', '--time', '1'])).rejects.toThrow(
      'Burst.Search: probe: no clip named "nope"; clips: "synthetic_0", "synthetic_1", "synthetic_2"',
    );
    await expect(searchCommand.run(['--library', libFile, '--clip', 'synthetic_0', '--time', '99'])).rejects.toThrow(
      /Burst\.Search: probe: time 99 s: "synthetic_0" lasts [\d.]+ s, and a 10-frame window from there needs until 99\.300 s/,
    );
    await expect(searchCommand.run(['--library', libFile, '--clip', 'synthetic_0', '--time', 'NaN'])).rejects.toThrow('--time: expected a number, got "NaN"');
    await expect(searchCommand.run(['--library', libFile, '--clip', 'synthetic_0', '--time', '1', '--offset', '1,x'])).rejects.toThrow('--offset: expected X,Z');
    await expect(searchCommand.run(['--clip', 'synthetic_0'])).rejects.toThrow('--time T (seconds into the clip) is required');
    const empty = join(dir, 'empty.burstlib');
    writeLibraryFile(empty, { clips: [] });
    await expect(searchCommand.run(['--library', empty, '--clip', 'a', '--time', '0'])).rejects.toThrow('Burst.Search: library: empty (no clips)');
  });

  it('makes a probe whose hand-over is its first frame only', () => {
    const lib = syntheticLibrary(1, 6, 2);
    const p = makeProbe(lib, { clip: 'synthetic_0', time: 0.2, yaw: 0, offset: [0, 0], noise: 0, seed: 1 }, 10, 30);
    expect(p.query.bodies.length).toBe(10 * BODY_FRAME_STRIDE);
    expect(p.options).toEqual({ earliest: 0, latest: 0, contactLimit: 0 });
  });
});
