/**
 * A seeded fuzz suite over the BVH fixtures and a library file (issue 13): every mutant is either
 * loaded with finite, valid data or refused with an Error whose message starts with "Burst." and
 * names the place (the file, and a line, frame, clip or joint), and no case takes long.
 *
 * BURST_FUZZ_CASES=N runs N cases of each kind (default 1500); BURST_FUZZ_SEED=S changes the seed.
 * A failure names the case, its mutation and the seed, so it can be replayed.
 */
import { readFileSync, readdirSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { POSE_STRIDE } from '../../src/core/character/layout.ts';
import { bvhToClip } from '../../src/core/motion/bvh-retarget.ts';
import type { Clip } from '../../src/core/motion/clip.ts';
import { parseLibrary, serializeLibrary } from '../../src/core/motion/library-file.ts';
import { MAX_CLIP_FRAMES, MAX_FPS, MIN_FPS } from '../../src/core/motion/limits.ts';
import { bodyFault, poseFault } from '../../src/core/motion/validate.ts';
import { rng, syntheticClip } from './search.fixture.ts';

const CASES = Number(process.env.BURST_FUZZ_CASES ?? 1500);
const SEED = Number(process.env.BURST_FUZZ_SEED ?? 13);
/** No single case may take longer than this, ms (a hang or a runaway allocation fails here). */
const CASE_MS = 2000;

const dir = new URL('../fixtures/bvh/', import.meta.url);
const FIXTURES = readdirSync(dir).filter((f) => f.endsWith('.bvh')).sort().map((f) => readFileSync(new URL(f, dir), 'utf8'));

const CRAFTED = ['1e39', '3.5e38', '-3.5e38', '3.4e38', '0', '-0', '1e-300', '1e300', '1e200', 'NaN', 'inf', '-1', '999999999', '0.0000001', '30', '1e7', '+', '.', '', '0x10', '1e', '--1', '4294967296'];
const CHARS = ['\0', '\n', '\r', '\t', ' ', '{', '}', '-', '.', 'e', 'E', '9', '0', 'x', '#', '\u00e9', '\ufeff'];

type Random = () => number;
const pick = <T,>(r: Random, a: readonly T[]): T => a[Math.floor(r() * a.length)]!;
const int = (r: Random, n: number) => Math.floor(r() * n);

/** One mutation of BVH text: a name for the report and the mutant. */
function mutateBvh(r: Random, text: string): [string, string] {
  const lines = text.split('\n');
  switch (int(r, 9)) {
    case 0: {
      const at = int(r, text.length);
      return [`truncate at ${at}`, text.slice(0, at)];
    }
    case 1: {
      const at = int(r, text.length);
      const c = pick(r, CHARS);
      return [`byte ${at} = ${JSON.stringify(c)}`, text.slice(0, at) + c + text.slice(at + 1)];
    }
    case 2: {
      // Replace one number token with a crafted value.
      const nums = [...text.matchAll(/-?\d+(\.\d+)?(e[+-]?\d+)?/gi)];
      const m = pick(r, nums);
      const v = pick(r, CRAFTED);
      return [`number at ${m.index} = ${JSON.stringify(v)}`, text.slice(0, m.index) + v + text.slice(m.index! + m[0].length)];
    }
    case 3: {
      const k = int(r, lines.length);
      return [`delete line ${k + 1}`, lines.filter((_, i) => i !== k).join('\n')];
    }
    case 4: {
      const k = int(r, lines.length);
      return [`duplicate line ${k + 1}`, [...lines.slice(0, k + 1), lines[k]!, ...lines.slice(k + 1)].join('\n')];
    }
    case 5: {
      const a = int(r, lines.length), b = int(r, lines.length);
      const l = lines.slice();
      [l[a], l[b]] = [l[b]!, l[a]!];
      return [`swap lines ${a + 1} and ${b + 1}`, l.join('\n')];
    }
    case 6: {
      const f = pick(r, [0, 1e200, -1, 1e-200, 1e6, 1e-9]);
      return [`OFFSETs x ${f}`, text.replace(/OFFSET ([^\n]*)/g, (_, v: string) => `OFFSET ${v.trim().split(/\s+/).map((x) => `${Number(x) * f}`).join(' ')}`)];
    }
    case 7: {
      const v = pick(r, ['1', '999999999', '0', '-3', '1.5', '5', '100000']);
      return [`Frames: ${v}`, text.replace(/Frames:[^\n]*/, `Frames: ${v}`)];
    }
    default: {
      const v = pick(r, ['30', '200', '0', '1e-7', '0.001', '1', '1e300', '-0.01', '0.0083333']);
      return [`Frame Time: ${v}`, text.replace(/Frame Time:[^\n]*/, `Frame Time: ${v}`)];
    }
  }
}

/** Why a loaded clip is not finite, valid data; null when it is. */
function clipFault(c: Clip): string | null {
  if (!(c.frameCount >= 1 && c.frameCount <= MAX_CLIP_FRAMES)) return `frame count ${c.frameCount}`;
  if (!(c.fps >= MIN_FPS && c.fps <= MAX_FPS)) return `fps ${c.fps}`;
  if (c.poses.length !== c.frameCount * POSE_STRIDE) return 'pose length';
  return poseFault(c.poses, c.frameCount) ?? bodyFault(c.bodies, c.frameCount);
}

/** Runs one case: null when it holds, else what went wrong. */
function check(load: () => Clip[], place: RegExp, prefix: string): string | null {
  const t0 = performance.now();
  let clips: Clip[] | null = null;
  let error: unknown = null;
  try {
    clips = load();
  } catch (e) {
    error = e;
  }
  const ms = performance.now() - t0;
  if (ms > CASE_MS) return `took ${ms.toFixed(0)} ms`;
  if (clips) {
    for (const c of clips) {
      const f = clipFault(c);
      if (f !== null) return `loaded with bad data: ${f}`;
    }
    return null;
  }
  if (!(error instanceof Error)) return `threw a non-Error: ${String(error)}`;
  const m = error.message;
  if (!m.startsWith(prefix)) return `message does not start with "${prefix}": ${m.slice(0, 300)}`;
  if (!place.test(m)) return `message names no place: ${m.slice(0, 300)}`;
  if (m.length > 2000) return `message of ${m.length} characters`;
  return null;
}

describe('fuzz', () => {
  it(`${CASES} BVH mutants are loaded with valid data or refused with a Burst error naming the place`, () => {
    const r = rng(SEED);
    const failures: string[] = [];
    let loaded = 0;
    for (let i = 0; i < CASES && failures.length < 5; i++) {
      const source = int(r, FIXTURES.length);
      let [what, text] = mutateBvh(r, FIXTURES[source]!);
      if (r() < 0.3) {
        const [w2, t2] = mutateBvh(r, text);
        what += `, then ${w2}`;
        text = t2;
      }
      const file = `fuzz-${i}.bvh`;
      // A place: the file and a line, or the clip (named after the file) and a frame, or a joint.
      const place = new RegExp(`(fuzz-${i}\\.bvh: line \\d+)|(fuzz-${i}(\\.bvh)?: .*(frame \\d+|joint|body|map|fps|units))`);
      let ok = false;
      const fault = check(() => {
        const c = bvhToClip(text, file);
        ok = true;
        return [c];
      }, place, 'Burst.');
      if (ok && fault === null) loaded++;
      if (fault !== null) failures.push(`case ${i} (seed ${SEED}, fixture ${source}, ${what}): ${fault}`);
    }
    expect(failures).toEqual([]);
    // The mutator must leave some files loadable, or it tests only the first line of the parser.
    expect(loaded).toBeGreaterThan(CASES / 20);
  });

  it(`${CASES} library mutants (version 2 and version 1) are loaded with valid data or refused naming the file`, () => {
    const r = rng(SEED + 1);
    const lib = { clips: [syntheticClip('walk', { seconds: 0.3, fps: 30, seed: 1 }), syntheticClip('kick', { seconds: 0.2, fps: 60, seed: 2 })] };
    const v2 = serializeLibrary(lib);
    const v2bodies = serializeLibrary(lib, { bodies: true });
    const asV1 = (b: Uint8Array) => {
      const out = b.slice(0, b.length - 4);
      new DataView(out.buffer).setUint32(8, 1, true);
      return out;
    };
    const bases = [v2, v2bodies, asV1(v2), asV1(v2bodies)];
    const failures: string[] = [];
    let v2loaded = 0, v1loaded = 0;
    for (let i = 0; i < CASES && failures.length < 5; i++) {
      const base = int(r, bases.length);
      let b = bases[base]!.slice();
      const view = () => new DataView(b.buffer, b.byteOffset, b.byteLength);
      let what: string;
      const kind = int(r, 6);
      if (kind === 0) {
        const at = int(r, b.length), bit = int(r, 8);
        b[at] ^= 1 << bit;
        what = `flip bit ${bit} of byte ${at}`;
      } else if (kind === 1) {
        const at = int(r, b.length);
        b[at] = int(r, 256);
        what = `byte ${at} = ${b[at]}`;
      } else if (kind === 2) {
        const n = int(r, b.length);
        b = b.slice(0, n);
        what = `truncate to ${n}`;
      } else if (kind === 3) {
        // A header or clip-table u32 field set to a crafted value.
        const at = pick(r, [8, 12, 16, 20, 24, 28, 32, 36, 48, 52, 56, 60, 64, 68]);
        const v = pick(r, [0, 1, 2, 3, 67, 112, 0xffffffff, 0x80000000, 1e6, int(r, 1 << 20)]);
        if (at + 4 <= b.length) view().setUint32(at, v, true);
        what = `u32 at ${at} = ${v}`;
      } else if (kind === 4) {
        // A clip's fps.
        const at = pick(r, [40, 64]);
        const v = pick(r, [0, -30, 1e-4, 0.5, 1, 1000, 1001, 1e300, NaN, Infinity, 30.000001]);
        view().setFloat64(at, v, true);
        what = `fps at ${at} = ${v}`;
      } else {
        // A pose value set to a crafted float32, inside the data.
        const d = view().getUint32(28, true);
        const at = d + 4 * int(r, (b.length - d - 4) / 4);
        const v = pick(r, [NaN, Infinity, -Infinity, 2, 0, 1e30, -1e-30, 1e5, 3.4e38, 0.5]);
        view().setFloat32(at, v, true);
        what = `float at ${at} = ${v}`;
      }
      const version = b.length >= 12 ? view().getUint32(8, true) : 0;
      let ok = false;
      const fault = check(() => {
        const l = parseLibrary(b, { file: 'fuzz.burstlib' });
        ok = true;
        return l.clips;
      }, /^Burst\.Library: fuzz\.burstlib: /, 'Burst.Library: fuzz.burstlib: ');
      if (ok && fault === null) {
        if (version === 2) v2loaded++;
        else v1loaded++;
      }
      if (fault !== null) failures.push(`case ${i} (seed ${SEED + 1}, base ${base}, ${what}): ${fault}`);
    }
    expect(failures).toEqual([]);
    // Version 1 has no checksum: some harmless mutants load. Version 2 loads only mutants that
    // change nothing the checksum covers (a flag bit it ignores in the version field cannot occur).
    expect(v1loaded).toBeGreaterThan(0);
    expect(v2loaded).toBeLessThan(CASES / 50);
  });
});
