import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { POSE_STRIDE } from '../../src/core/character/layout.ts';
import type { MotionLibrary } from '../../src/core/motion/clip.ts';
import { makeClip } from '../../src/core/motion/clip-ops.ts';
import { mergeLibraries, parseLibrary, serializeLibrary } from '../../src/core/motion/library-file.ts';
import { readLibraryDir, writeLibraryFile } from '../../src/core/motion/node-library.ts';
import { fetchLibrary } from '../../src/core/motion/shipped.ts';

function lib(names: string[], seed = 1): MotionLibrary {
  let s = seed;
  const rand = () => ((s = (s * 16807) % 2147483647) / 2147483647);
  return {
    clips: names.map((name, i) => {
      const frames = 3 + i;
      const poses = new Float32Array(frames * POSE_STRIDE);
      for (let f = 0; f < frames; f++) {
        for (let k = 0; k < 3; k++) poses[f * POSE_STRIDE + k] = rand();
        for (let q = 3; q < POSE_STRIDE; q += 4) {
          const v = [rand() - 0.5, rand() - 0.5, rand() - 0.5, rand() - 0.5];
          const n = Math.hypot(...v);
          for (let k = 0; k < 4; k++) poses[f * POSE_STRIDE + q + k] = v[k]! / n;
        }
      }
      return makeClip(name, 24 + i * 6.5, poses, { mirrored: i % 2 === 1, source: `test ${name} ünïcode` });
    }),
  };
}

describe('library file', () => {
  it('round-trips names, fps, mirrored flags, sources and poses exactly, and recomputes bodies', () => {
    const a = lib(['walk', 'walk (mirrored)', 'kick']);
    const b = parseLibrary(serializeLibrary(a));
    expect(b.clips.map((c) => [c.name, c.fps, c.mirrored, c.source, c.frameCount])).toEqual(
      a.clips.map((c) => [c.name, c.fps, c.mirrored, c.source, c.frameCount]),
    );
    b.clips.forEach((c, i) => {
      expect(c.poses).toEqual(a.clips[i]!.poses);
      expect(c.bodies).toEqual(a.clips[i]!.bodies);
    });
  });

  it('stores bodies when asked and reads them back without FK', () => {
    const a = lib(['one']);
    const plain = serializeLibrary(a);
    const withBodies = serializeLibrary(a, { bodies: true });
    expect(withBodies.length).toBe(plain.length + 4 * a.clips[0]!.bodies.length);
    // Tamper with a stored body: the reader must return what was stored, not recompute.
    const tampered = { clips: [{ ...a.clips[0]!, bodies: a.clips[0]!.bodies.map((v, k) => (k === 0 ? 42 : v)) }] };
    expect(parseLibrary(serializeLibrary(tampered, { bodies: true })).clips[0]!.bodies[0]).toBe(42);
  });

  it('refuses bad magic, versions, strides, truncation and NaN, naming the file', () => {
    const good = serializeLibrary(lib(['a', 'b']));
    const bad = (edit: (b: Uint8Array) => Uint8Array) => () => parseLibrary(edit(good.slice()), { file: 'x.burstlib' });
    expect(bad((b) => { b[0] = 0x58; return b; })).toThrow('Burst.Library: x.burstlib: expected magic "BURSTLIB", got "XURSTLIB"');
    expect(bad((b) => { new DataView(b.buffer).setUint32(8, 9, true); return b; })).toThrow('unsupported version 9');
    expect(bad((b) => { new DataView(b.buffer).setUint32(16, 66, true); return b; })).toThrow('pose stride 66, expected 67');
    expect(bad((b) => b.subarray(0, b.length - 4))).toThrow(/Burst\.Library: x\.burstlib: expected \d+ bytes for 2 clips, got \d+ \(truncated\)/);
    expect(bad((b) => b.subarray(0, 10))).toThrow('too short for a header');
    const nan = good.slice();
    const dataOffset = new DataView(nan.buffer).getUint32(28, true);
    new DataView(nan.buffer).setFloat32(dataOffset + 4 * (POSE_STRIDE + 5), NaN, true);
    expect(() => parseLibrary(nan, { file: 'x.burstlib' })).toThrow('Burst.Library: x.burstlib: clip "a": frame 1: value 5 is NaN');
  });

  it('merges a user library after the shipped one, and refuses a clip name in both, naming both sources', () => {
    const shipped = lib(['walk', 'kick']);
    const own = lib(['fall', 'stagger'], 7);
    const merged = mergeLibraries([shipped, own], ['the shipped library', 'my-library']);
    expect(merged.clips.map((c) => c.name)).toEqual(['walk', 'kick', 'fall', 'stagger']);
    expect(merged.clips[2]).toBe(own.clips[0]);
    const clash = lib(['fall', 'kick'], 9);
    expect(() => mergeLibraries([shipped, clash], ['the shipped library', 'my-library'])).toThrow(
      'Burst.Library: clip "kick" is in both the shipped library (source test kick ünïcode) and my-library (source test kick ünïcode); rename one',
    );
    expect(() => mergeLibraries([lib(['a', 'a'])])).toThrow('clip "a" is twice in library 1');
  });

  it('refuses duplicate clip names on write', () => {
    expect(() => serializeLibrary(lib(['a', 'a']))).toThrow('Burst.Library: clip 1: duplicate name "a"');
  });

  it('reads a directory of library files as one library, and skips a file that repeats a clip name of an earlier file', () => {
    const dir = mkdtempSync(join(tmpdir(), 'burst-lib-'));
    writeLibraryFile(join(dir, 'b.burstlib'), lib(['kick']));
    writeLibraryFile(join(dir, 'a.burstlib'), lib(['walk', 'run']));
    writeFileSync(join(dir, 'notes.txt'), 'ignored');
    expect(readLibraryDir(dir).clips.map((c) => c.name)).toEqual(['walk', 'run', 'kick']);
    writeLibraryFile(join(dir, 'c.burstlib'), lib(['run']));
    // A later file that repeats a name is skipped and named; the others still load (issue 13).
    const skipped: string[] = [];
    expect(readLibraryDir(dir, { onSkip: (_f, m) => skipped.push(m) }).clips.map((c) => c.name)).toEqual(['walk', 'run', 'kick']);
    expect(skipped).toEqual([`Burst.Library: ${join(dir, 'c.burstlib')}: clip "run" is already in ${join(dir, 'a.burstlib')}`]);
  });

  it('fetchLibrary needs a URL (a bundled game serves the shipped file at a path of its own) and says where the shipped one comes from', async () => {
    await expect((fetchLibrary as (u?: string) => Promise<unknown>)()).rejects.toThrow("Burst.Library: fetchLibrary needs the URL of a .burstlib file, got undefined; for the shipped library, use fetchShippedLibrary() from 'burst/shipped-library'");
    await expect(fetchLibrary('')).rejects.toThrow('got an empty string');
  });
});
