/**
 * Issue 13: every bad input a clear error, a bad file never poisons a library folder, bounded
 * memory. Each test reproduces one finding of the issue.
 */
import { spawn, spawnSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, readFileSync, readdirSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterEach, describe, expect, it, vi } from 'vitest';
import { CliError, numberFlag, parseDecimal } from '../../src/cli/command.ts';
import { LOCK_FILE } from '../../src/cli/dir-lock.ts';
import importCommand from '../../src/cli/commands/import.ts';
import { listClips } from '../../src/cli/commands/library.ts';
import { main } from '../../src/cli/main.ts';
import { POSE_STRIDE } from '../../src/core/character/layout.ts';
import { parseBvhMap } from '../../src/core/motion/bvh-maps.ts';
import { parseBvh } from '../../src/core/motion/bvh-parse.ts';
import { bvhToClip } from '../../src/core/motion/bvh-retarget.ts';
import { makeClip, resampleClip } from '../../src/core/motion/clip-ops.ts';
import type { Clip, MotionLibrary } from '../../src/core/motion/clip.ts';
import { LIBRARY_VERSION, parseLibrary, serializeLibrary } from '../../src/core/motion/library-file.ts';
import { MAX_CLIP_SECONDS, MAX_FPS, MIN_FPS } from '../../src/core/motion/limits.ts';
import { readLibraryDir, writeLibraryFile } from '../../src/core/motion/node-library.ts';
import { syntheticClip } from './search.fixture.ts';

const root = new URL('../../', import.meta.url).pathname;
const fixture = (name: string) => readFileSync(new URL(`../fixtures/bvh/${name}`, import.meta.url), 'utf8');
const CMU = fixture('cmu-tpose.bvh');
const lines = (t: string) => t.split('\n');
/** Line number (1-based) of the first line of `text` that starts (after indentation) with `head`. */
const lineOf = (text: string, head: string) => lines(text).findIndex((l) => l.trim().startsWith(head)) + 1;
/** `text` with its first MOTION row's first value replaced. */
function firstValue(text: string, value: string): string {
  const l = lines(text);
  const row = lineOf(text, 'Frame Time') ; // the row after Frame Time (0-based index = line number)
  const vals = l[row]!.trim().split(/\s+/);
  vals[0] = value;
  l[row] = vals.join(' ');
  return l.join('\n');
}
const tmp = (p: string) => mkdtempSync(join(tmpdir(), `burst-${p}-`));
const lib = (names: string[]): MotionLibrary => ({ clips: names.map((n, i) => syntheticClip(n, { seconds: 0.5, fps: 30, seed: i + 1 })) });

function quiet() {
  const err: string[] = [];
  vi.spyOn(console, 'log').mockImplementation(() => undefined);
  vi.spyOn(console, 'error').mockImplementation((...a: unknown[]) => void err.push(a.join(' ')));
  vi.spyOn(console, 'warn').mockImplementation((...a: unknown[]) => void err.push(a.join(' ')));
  return err;
}
afterEach(() => vi.restoreAllMocks());

describe('1. no NaN pose is ever written, a bad file never poisons a folder', () => {
  it('MOTION values beyond float32 (1e39, 3.5e38) are refused with their line', () => {
    const row = lineOf(CMU, 'Frame Time') + 1;
    for (const v of ['1e39', '3.5e38', '-3.5e38']) {
      expect(() => parseBvh(firstValue(CMU, v), 'f.bvh')).toThrow(`Burst.BVH: f.bvh: line ${row}: value 1: ${v} is beyond the float32 range`);
    }
  });

  it('all-zero OFFSETs are refused, not written as NaN poses', () => {
    const zero = CMU.replace(/OFFSET [^\n]*/g, 'OFFSET 0 0 0');
    expect(() => bvhToClip(zero, 'zero.bvh')).toThrow(/^Burst\.BVH: zero\.bvh: .*(line \d+|joint)/);
  });

  it('OFFSETs times 1e200 are refused with their line', () => {
    const huge = CMU.replace(/OFFSET ([^\n]*)/g, (_, v: string) => `OFFSET ${v.trim().split(/\s+/).map((x) => `${Number(x) * 1e200}`).join(' ')}`);
    expect(() => bvhToClip(huge, 'huge.bvh')).toThrow(/^Burst\.BVH: huge\.bvh: line \d+: OFFSET [xyz] .* out of range/);
  });

  it('makeClip and serializeLibrary refuse non-finite and non-unit poses, naming the clip, frame and value', () => {
    const good = syntheticClip('walk', { seconds: 0.5, fps: 30, seed: 1 });
    const nan = good.poses.slice();
    nan[POSE_STRIDE + 4] = NaN;
    expect(() => makeClip('walk', 30, nan)).toThrow('Burst.Clip: walk: frame 1: value 4 is NaN (root rotation)');
    const long = good.poses.slice();
    long[POSE_STRIDE + 7] *= 3; // joint 0's quaternion x
    expect(() => makeClip('walk', 30, long)).toThrow(/Burst\.Clip: walk: frame 1: joint 0 rotation has norm [\d.]+ \(expected 1\)/);
    const bad: Clip = { ...good, poses: nan };
    expect(() => serializeLibrary({ clips: [bad] })).toThrow('Burst.Library: clip "walk": frame 1: value 4 is NaN (root rotation)');
  });

  it('a folder read skips and names a bad file (readLibraryDir, burst library DIR, import --out DIR)', async () => {
    const dir = tmp('skip');
    writeLibraryFile(join(dir, 'a.burstlib'), lib(['walk']));
    writeFileSync(join(dir, 'b.burstlib'), 'not a library at all, but long enough for a header');
    const skipped: string[] = [];
    const l = readLibraryDir(dir, { onSkip: (file, message) => skipped.push(`${file}: ${message}`) });
    expect(l.clips.map((c) => c.name)).toEqual(['walk']);
    expect(skipped).toHaveLength(1);
    expect(skipped[0]).toContain(join(dir, 'b.burstlib'));
    expect(skipped[0]).toContain('expected magic');
    const err = quiet();
    expect(listClips(dir).map((c) => c.name)).toEqual(['walk']);
    expect(err.join('\n')).toContain(`skipped ${join(dir, 'b.burstlib')}`);
    const bvh = join(dir, 'cmu.bvh');
    writeFileSync(bvh, CMU);
    expect(await importCommand.run([bvh, '--out', dir, '--no-mirror'])).toBe(0);
    expect(readdirSync(dir).sort()).toEqual(['a.burstlib', 'b.burstlib', 'cmu.burstlib', 'cmu.bvh']);
  });

  it('a folder of only bad files is refused, naming them', () => {
    const dir = tmp('allbad');
    writeFileSync(join(dir, 'b.burstlib'), 'x');
    expect(() => readLibraryDir(dir, { onSkip: () => undefined })).toThrow(`Burst.Library: ${dir}: no readable .burstlib file (skipped ${join(dir, 'b.burstlib')}`);
  });
});

describe('2. frame rates and durations are bounded at every entry', () => {
  it('states sensible bounds', () => {
    expect(MIN_FPS).toBeGreaterThan(0);
    expect(MAX_FPS).toBeLessThanOrEqual(10_000);
    expect(MAX_CLIP_SECONDS).toBeLessThanOrEqual(3600);
  });

  it('BVH Frame Time out of range names the line and the value (not "fps 0")', () => {
    const at = lineOf(CMU, 'Frame Time');
    for (const t of ['30', '200', '1e-7']) {
      const text = CMU.replace(/Frame Time:[^\n]*/, `Frame Time: ${t}`);
      expect(() => bvhToClip(text, 'slow.bvh')).toThrow(`Burst.BVH: slow.bvh: line ${at}: Frame Time ${t} s is out of range (${1 / MAX_FPS} to ${1 / MIN_FPS} s, ${MIN_FPS} to ${MAX_FPS} fps)`);
    }
  });

  it('a BVH clip longer than the bound is refused, naming the Frames line', () => {
    const head = ['HIERARCHY', 'ROOT A', '{', 'OFFSET 0 0 0', 'CHANNELS 3 Xposition Yposition Zposition', '}', 'MOTION'];
    const rows = (n: number) => Array.from({ length: n }, () => '0 0 0');
    const at = (n: number, t: number) => [...head, `Frames: ${n}`, `Frame Time: ${t}`, ...rows(n)].join('\n');
    expect(parseBvh(at(MAX_CLIP_SECONDS + 1, 1), 'f.bvh').frameCount).toBe(MAX_CLIP_SECONDS + 1); // exactly the bound
    expect(() => parseBvh(at(MAX_CLIP_SECONDS + 2, 1), 'f.bvh')).toThrow(`Burst.BVH: f.bvh: line 8: ${MAX_CLIP_SECONDS + 2} frames at a Frame Time of 1 s last ${MAX_CLIP_SECONDS + 1}.0 s, longer than ${MAX_CLIP_SECONDS} s`);
  });

  it('a .burstlib fps out of range is refused naming the clip and the fps field', () => {
    for (const fps of [1e-4, 1e300, 1e5]) {
      const b = serializeLibrary(lib(['walk']));
      // Write the fps field of clip 0 (entry at 32, fps at +8) and re-seal the checksum.
      new DataView(b.buffer).setFloat64(32 + 8, fps, true);
      const v1 = asVersion1(b);
      expect(() => parseLibrary(v1, { file: 'x.burstlib' })).toThrow(`Burst.Library: x.burstlib: clip 0 ("walk"): fps ${fps} is out of range (${MIN_FPS} to ${MAX_FPS})`);
    }
  });

  it('makeClip and resampleClip refuse rates and durations beyond the bounds', () => {
    const c = syntheticClip('walk', { seconds: 0.5, fps: 30, seed: 1 });
    expect(() => resampleClip(c, 1e7)).toThrow(`Burst.Clip: walk: fps 10000000 is out of range (${MIN_FPS} to ${MAX_FPS})`);
    expect(() => makeClip('slow', 1e-4, c.poses.slice())).toThrow(`Burst.Clip: slow: fps 0.0001 is out of range`);
    expect(() => makeClip('long', MIN_FPS, new Float32Array(POSE_STRIDE * (MAX_CLIP_SECONDS * MIN_FPS + 2)))).toThrow(/Burst\.Clip: long: \d+ frames at 1 fps is [\d.]+ s, longer than 3600 s/);
  });

  it('import --fps 1e7 is refused before anything is read', async () => {
    quiet();
    await expect(importCommand.run(['x.bvh', '--out', tmp('fps'), '--fps', '1e7'])).rejects.toThrow(`--fps: expected ${MIN_FPS} to ${MAX_FPS} frames per second, got 1e7`);
  });
});

describe('3. deep hierarchies', () => {
  it('20,000 nested joints are read without overflowing the stack', () => {
    const n = 20_000;
    const out = ['HIERARCHY', 'ROOT J0', '{', 'OFFSET 0 0 0', 'CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation'];
    for (let i = 1; i < n; i++) out.push(`JOINT J${i}`, '{', 'OFFSET 0 1 0', 'CHANNELS 3 Zrotation Xrotation Yrotation');
    for (let i = 0; i < n; i++) out.push('}');
    out.push('MOTION', 'Frames: 1', 'Frame Time: 0.01', new Array(6 + 3 * (n - 1)).fill('0').join(' '));
    const b = parseBvh(out.join('\n'), 'deep.bvh');
    expect(b.joints.length).toBe(n);
    expect(b.joints[n - 1]!.parent).toBe(n - 2);
    expect(b.joints[n - 1]!.line).toBe(6 + 4 * (n - 2));
  });
});

describe('4. the motion rows decide the frame count', () => {
  const rowsIn = (t: string) => lines(t).length - lineOf(t, 'Frame Time') - (t.endsWith('\n') ? 1 : 0);
  it('Frames: 999999999 with few rows is no allocation: the rows are read, with a warning naming the line', () => {
    const at = lineOf(CMU, 'Frames:');
    const b = parseBvh(CMU.replace(/Frames:[^\n]*/, 'Frames: 999999999'), 'f.bvh');
    expect(b.frameCount).toBe(rowsIn(CMU));
    expect(b.motion.length).toBe(b.frameCount * b.channelCount);
    expect(b.warnings).toEqual([`Burst.BVH: f.bvh: line ${at}: "Frames:" declares 999999999 frames, the motion has ${rowsIn(CMU)} rows; read ${rowsIn(CMU)}`]);
  });

  it('a header that disagrees by a few rows is read, with a warning', () => {
    const n = rowsIn(CMU);
    expect(parseBvh(CMU.replace(/Frames:[^\n]*/, `Frames: ${n - 3}`), 'f.bvh').frameCount).toBe(n);
    expect(parseBvh(CMU.replace(/Frames:[^\n]*/, `Frames: ${n + 2}`), 'f.bvh').warnings[0]).toContain(`declares ${n + 2} frames, the motion has ${n} rows`);
    expect(parseBvh(CMU, 'f.bvh').warnings).toEqual([]);
  });

  it('a malformed row is still refused with its line', () => {
    const l = lines(CMU);
    const row = lineOf(CMU, 'Frame Time') + 2;
    l[row - 1] = l[row - 1]!.split(' ').slice(0, 5).join(' ');
    expect(() => parseBvh(l.join('\n'), 'f.bvh')).toThrow(`Burst.BVH: f.bvh: line ${row}: expected`);
  });
});

describe('5. numbers from the command line are decimal numbers or refused', () => {
  it('refuses empty, hexadecimal, binary, padded and infinite values', () => {
    for (const v of ['', ' ', '0x10', '0b1', '0o7', ' 5', '5 ', 'Infinity', '1_000', '1e', '.', '+']) {
      expect(() => numberFlag({ facing: v }, 'facing', 0), v).toThrow(CliError);
      expect(() => numberFlag({ facing: v }, 'facing', 0), v).toThrow(`--facing: expected a number, got "${v}" (a decimal number such as 0.15, -45 or 1e3)`);
    }
  });

  it('reads decimal numbers as Number() does', () => {
    for (const v of ['0', '-45', '+3', '0.15', '.5', '5.', '1e3', '-2.5E-2']) expect(parseDecimal(v)).toBe(Number(v));
    expect(numberFlag({ delay: '0.2' }, 'delay', 0.15)).toBe(0.2);
  });

  it('respond --delay "" and search --offset 0x10,0 are refused, not run as 0 or 16', async () => {
    const err = quiet();
    expect(await main(['respond', '--attacker', 'a', '--recipient', 'b', '--delay', ''])).toBe(2);
    expect(err.join('\n')).toContain('--delay: expected a number, got ""');
    expect(await main(['search', '--clip', 'a', '--time', '0', '--offset', '0x10,0'])).toBe(2);
    expect(err.join('\n')).toContain('--offset');
  });
});

/** The same library as a version 1 file (no checksum): version 1 and the checksum trailer removed. */
function asVersion1(b: Uint8Array): Uint8Array {
  const v = new DataView(b.buffer, b.byteOffset, b.byteLength);
  if (v.getUint32(8, true) === 1) return b;
  const out = b.slice(0, b.length - 4);
  new DataView(out.buffer).setUint32(8, 1, true);
  return out;
}

describe('6. library files carry a checksum and are checked at load', () => {
  it('writes version 2 and refuses every flipped bit, with "checksum" where no other check can tell', () => {
    expect(LIBRARY_VERSION).toBe(2);
    const good = serializeLibrary(lib(['a', 'b']));
    expect(new DataView(good.buffer).getUint32(8, true)).toBe(2);
    expect(parseLibrary(good).clips.map((c) => c.name)).toEqual(['a', 'b']);
    // Byte 40: the low byte of clip 0's fps (a change of 1e-14 fps); the last byte: the checksum itself;
    // a name byte ("a" to "q"); the lowest mantissa bit of a pose value.
    const d = new DataView(good.buffer).getUint32(28, true);
    for (const [at, bit] of [[40, 0x10], [good.length - 1, 1], [32 + 24 * 2, 0x10], [d + 4 * 70, 1]] as const) {
      const b = good.slice();
      b[at] ^= bit;
      expect(() => parseLibrary(b, { file: 'x.burstlib' }), `byte ${at}`).toThrow(/^Burst\.Library: x\.burstlib: checksum [0-9a-f]{8} in the last 4 bytes does not match/);
    }
    for (let at = 0; at < good.length; at += 7) {
      const b = good.slice();
      b[at] ^= 1 << (at % 8);
      expect(() => parseLibrary(b, { file: 'x.burstlib' }), `byte ${at}`).toThrow(/^Burst\.Library: x\.burstlib: /);
    }
  });

  it('still reads version 1 files, and checks their quaternion norms and stored bodies', () => {
    const good = serializeLibrary(lib(['a']));
    const v1 = asVersion1(good);
    expect(parseLibrary(v1).clips[0]!.poses).toEqual(parseLibrary(good).clips[0]!.poses);
    const d = new DataView(v1.buffer).getUint32(28, true);
    const q = v1.slice();
    new DataView(q.buffer).setFloat32(d + 4 * (POSE_STRIDE + 3), 2, true); // frame 1's root rotation x
    expect(() => parseLibrary(q, { file: 'x.burstlib' })).toThrow(/Burst\.Library: x\.burstlib: clip "a": frame 1: root rotation has norm [\d.]+ \(expected 1\)/);
    const withBodies = asVersion1(serializeLibrary(lib(['a']), { bodies: true }));
    const bd = withBodies.slice();
    const frames = parseLibrary(good).clips[0]!.frameCount;
    new DataView(bd.buffer).setFloat32(d + 4 * (frames * POSE_STRIDE + 3), 5, true); // body 0 of frame 0, quaternion x
    expect(() => parseLibrary(bd, { file: 'x.burstlib' })).toThrow(/Burst\.Library: x\.burstlib: clip "a": frame 0: body 0 rotation has norm [\d.]+ \(expected 1\)/);
  });

  it('the shipped library still loads', async () => {
    const { loadShippedLibrary } = await import('../../src/core/motion/node-library.ts');
    expect((await loadShippedLibrary()).clips.length).toBe(40);
  });
});

describe('7. a failed write cleans up and names the path', () => {
  it('leaves no NAME.burstlib.tmp-PID and names the file', () => {
    const dir = tmp('write');
    const target = join(dir, 'x.burstlib');
    mkdirSync(join(target, 'inside'), { recursive: true }); // a non-empty folder where the file goes: rename fails
    expect(() => writeLibraryFile(target, lib(['a']))).toThrow(`Burst.Library: ${target}: cannot write`);
    expect(readdirSync(dir)).toEqual(['x.burstlib']);
  });
});

describe('8. imports into one folder take turns', () => {
  it('an import waits for a live lock holder and then refuses, naming it; a dead holder\'s lock is taken over', async () => {
    quiet();
    const dir = tmp('lock');
    const bvh = join(dir, 'cmu.bvh');
    writeFileSync(bvh, CMU);
    const holder = spawn('sleep', ['30']);
    try {
      writeFileSync(join(dir, LOCK_FILE), String(holder.pid));
      const t0 = Date.now();
      await expect(importCommand.run([bvh, '--out', dir])).rejects.toThrow(`${join(dir, LOCK_FILE)}: another import (process ${holder.pid}) is writing into ${dir}`);
      expect(Date.now() - t0).toBeGreaterThan(1000); // it waited for the holder first
      expect(readdirSync(dir).sort()).toEqual([LOCK_FILE, 'cmu.bvh']);
    } finally {
      holder.kill();
    }
    await new Promise((r) => holder.once('exit', r));
    // The holder is gone: its lock is stale, taken over and removed after the write.
    expect(await importCommand.run([bvh, '--out', dir])).toBe(0);
    expect(readdirSync(dir).sort()).toEqual(['cmu.burstlib', 'cmu.bvh']);
  }, 20_000);

  it('two concurrent imports of the same clip into one folder: exactly one writes', async () => {
    const dir = tmp('race');
    const bvh = join(dir, 'walk.bvh');
    writeFileSync(bvh, CMU);
    const run = (name: string) => new Promise<number>((resolve) => {
      const p = spawn(process.execPath, ['bin/burst.js', 'import', bvh, '--out', dir, '--name', name], { cwd: root, stdio: 'ignore' });
      p.on('exit', (code) => resolve(code ?? -1));
    });
    const codes = await Promise.all([run('a'), run('b')]);
    expect(codes.sort()).toEqual([0, 1]);
    expect(readdirSync(dir).filter((f) => f.endsWith('.burstlib'))).toHaveLength(1);
  }, 60_000);
});

describe('9. bad --out targets are refused before mkdir', () => {
  it('--out "" is refused', async () => {
    quiet();
    await expect(importCommand.run(['tests/fixtures/bvh/cmu-tpose.bvh', '--out', ''])).rejects.toThrow('--out: expected a directory, got an empty path');
  });

  it('--out /proc/x fails at once instead of hanging', () => {
    const r = spawnSync(process.execPath, ['bin/burst.js', 'import', 'tests/fixtures/bvh/cmu-tpose.bvh', '--out', '/proc/burst-x/y'], {
      cwd: root, encoding: 'utf8', timeout: 30_000,
    });
    expect(r.error).toBeUndefined(); // not killed by the timeout
    expect(r.status).toBe(1);
    expect(r.stderr).toContain('/proc/burst-x');
  }, 40_000);
});

describe('10. echoed input is capped', () => {
  it('a 100 KB joint name and a 1 MB token are not echoed whole', () => {
    const name = 'J'.repeat(100_000);
    const text = CMU.replace('ROOT Hips', `ROOT ${name}`).replace(/JOINT LowerBack/, `JOINT ${name}`);
    let msg = '';
    try { parseBvh(text, 'n.bvh'); } catch (e) { msg = (e as Error).message; }
    expect(msg).toMatch(/^Burst\.BVH: n\.bvh: line \d+: /);
    expect(msg.length).toBeLessThan(600);
    expect(msg).toContain('(100000 characters)');
    const token = CMU.replace('MOTION', `MOTION ${'x'.repeat(1_000_000)}`);
    try { parseBvh(token, 't.bvh'); } catch (e) { msg = (e as Error).message; }
    expect(msg.length).toBeLessThan(600);
  });

  it('a joint map listing 100,000 candidates (a 1.6 MB joint list) or a 100 KB body name is not echoed whole', () => {
    const candidates = Array.from({ length: 100_000 }, (_, i) => `NoSuchJoint${i}`);
    let msg = '';
    try { bvhToClip(CMU, 'm.bvh', { map: { pelvis: candidates } }); } catch (e) { msg = (e as Error).message; }
    expect(msg).toMatch(/^Burst\.BVH: m\.bvh: map "user map": body pelvis needs one of the joints "NoSuchJoint0"/);
    expect(msg.length).toBeLessThan(1000);
    expect(msg).toContain('100000 candidates');
    try { parseBvhMap(JSON.stringify({ ['b'.repeat(100_000)]: 'Hips' }), 'map.json'); } catch (e) { msg = (e as Error).message; }
    expect(msg).toMatch(/^Burst\.BVH: map map\.json: unknown body "b+\.\.\. \(100000 characters\)"/);
    expect(msg.length).toBeLessThan(1000);
  });

  it('a 100 KB clip name is refused on write and at load, and capped in the message', () => {
    const long = 'c'.repeat(100_000);
    const clip = { ...lib(['a']).clips[0]!, name: long };
    let msg = '';
    try { serializeLibrary({ clips: [clip] }); } catch (e) { msg = (e as Error).message; }
    expect(msg).toMatch(/^Burst\.Library: clip "c+\.\.\. \(100000 characters\)": a name of 100000 bytes is too long \(at most 1024\)$/);
    const b = asVersion1(serializeLibrary(lib(['a'])));
    new DataView(b.buffer).setUint32(32 + 16, 100_000, true);
    expect(() => parseLibrary(b, { file: 'x.burstlib' })).toThrow('Burst.Library: x.burstlib: clip 0: a name of 100000 bytes or a source of');
  });
});
