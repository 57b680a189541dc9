/**
 * A BVH reader for real files: any hierarchy (one root), any channel order and rotation order,
 * 1 to 6 channels per joint, End Site, CRLF or LF, scientific notation, tens of thousands of
 * frames. It scans character codes once, with its own number parser (no regex, no split per line).
 *
 * The result keeps the file's units and degrees; bvh-retarget.ts converts to Burst's metres and
 * radians. Errors are thrown as `Burst.BVH: FILE: line N: what was expected, what was found`; text
 * echoed from the file is capped (echo.ts).
 *
 * Bounds (limits.ts): Frame Time from 1 / MAX_FPS to 1 / MIN_FPS seconds (1 ms to 1 s), at most
 * MAX_CLIP_FRAMES rows and MAX_CLIP_SECONDS of motion, joint names of at most MAX_NAME characters,
 * OFFSET and End Site components of at most MAX_OFFSET file units in magnitude, MOTION values
 * within the float32 range (they are stored as float32). The hierarchy may nest to any depth.
 */
import { ECHO_LIMIT, echo } from '../echo.ts';
import { MAX_CLIP_FRAMES, MAX_CLIP_SECONDS, MAX_FPS, MIN_FPS } from './limits.ts';

/** Channel codes, in the order of CHANNEL_NAMES. */
export const X_POSITION = 0, Y_POSITION = 1, Z_POSITION = 2, X_ROTATION = 3, Y_ROTATION = 4, Z_ROTATION = 5;
export const CHANNEL_NAMES = ['Xposition', 'Yposition', 'Zposition', 'Xrotation', 'Yrotation', 'Zrotation'] as const;

export interface BvhJoint {
  name: string;
  /** Index of the parent joint in Bvh.joints; -1 for the root. Parents come before children. */
  parent: number;
  /** Rest offset from the parent joint, in the parent's frame, file units. */
  offset: [number, number, number];
  /** Channel codes in file order (X_POSITION ... Z_ROTATION). */
  channels: Uint8Array;
  /** Index of this joint's first channel within a frame's values. */
  channelStart: number;
  /** The End Site offset (file units) when the joint ends a chain, else null. */
  endSite: [number, number, number] | null;
  /** Line of the joint's ROOT/JOINT keyword (1-based), for messages. */
  line: number;
}

export interface Bvh {
  /** Names the file in messages. */
  file: string;
  joints: BvhJoint[];
  frameCount: number;
  /** Seconds per frame. */
  frameTime: number;
  /** Values per frame: the sum of every joint's channel count. */
  channelCount: number;
  /** frameCount * channelCount values, frame-major, file units and degrees. Owned by this object. */
  motion: Float32Array;
  /**
   * What was read despite a fault, each as `Burst.BVH: FILE: line N: ...` (a `Frames:` header that
   * disagrees with the motion rows: the rows decide the frame count).
   */
  warnings: string[];
}

/** Longest joint name, characters. */
export const MAX_NAME = 256;
/** Largest OFFSET or End Site component, file units (a kilometre in millimetres). */
export const MAX_OFFSET = 1e6;
/** Largest float32. */
const FLOAT32_MAX = 3.4028234663852886e38;

const POW10 = [1, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22];

class Reader {
  i = 0;
  line = 1;
  start = 0;
  end = 0;
  constructor(readonly s: string, readonly file: string) {}

  fail(what: string, line = this.line): never {
    throw new Error(`Burst.BVH: ${this.file}: line ${line}: ${what}`);
  }

  /** Advances to the next whitespace-separated token; false at the end of the text. */
  next(): boolean {
    const s = this.s;
    const n = s.length;
    let i = this.i;
    for (; i < n; i++) {
      const c = s.charCodeAt(i);
      if (c === 10) this.line++;
      else if (c !== 32 && c !== 9 && c !== 13 && c !== 12 && c !== 11 && c !== 0xfeff) break;
    }
    if (i >= n) {
      this.i = i;
      this.start = this.end = n;
      return false;
    }
    this.start = i;
    for (; i < n; i++) {
      const c = s.charCodeAt(i);
      if (c === 32 || c === 9 || c === 10 || c === 13 || c === 12 || c === 11) break;
    }
    this.end = i;
    this.i = i;
    return true;
  }

  /** Consumes and returns the text from here to the end of the line (the line break stays). */
  restOfLine(): string {
    const s = this.s;
    let i = this.i;
    const n = s.length;
    while (i < n && s.charCodeAt(i) !== 10) i++;
    const text = s.slice(this.i, i).replace(/\r$/, '');
    this.i = i;
    return text;
  }

  token(): string {
    return this.s.slice(this.start, this.end);
  }

  /** The current token for a message, capped (echo.ts). */
  shown(): string {
    const n = this.end - this.start;
    return n <= ECHO_LIMIT ? this.token() : `${this.s.slice(this.start, this.start + ECHO_LIMIT)}... (${n} characters)`;
  }

  is(word: string): boolean {
    return this.end - this.start === word.length && this.s.startsWith(word, this.start);
  }

  expect(word: string, context: string): void {
    if (!this.next()) this.fail(`unexpected end of file: expected "${word}" ${context}`);
    if (!this.is(word)) this.fail(`expected "${word}" ${context}, got "${this.shown()}"`);
  }

  /** Parses the current token as a number, NaN if it is not one. */
  numberHere(): number {
    return parseNumber(this.s, this.start, this.end);
  }

  number(what: string): number {
    if (!this.next()) this.fail(`unexpected end of file: expected ${what}`);
    const v = this.numberHere();
    if (!Number.isFinite(v)) this.fail(`expected ${what} (a finite number), got "${this.shown()}"`);
    return v;
  }

  /** An OFFSET or End Site component: a number of at most MAX_OFFSET in magnitude. */
  offset(what: string): number {
    const v = this.number(what);
    if (Math.abs(v) > MAX_OFFSET) this.fail(`${what} ${this.shown()} is out of range (at most ${MAX_OFFSET} file units in magnitude)`);
    return v;
  }
}

/** Parses s[start, end) as a decimal number (sign, digits, point, exponent); NaN if it is not one. */
export function parseNumber(s: string, start: number, end: number): number {
  let i = start;
  let neg = false;
  let c = s.charCodeAt(i);
  if (c === 45 || c === 43) {
    neg = c === 45;
    c = s.charCodeAt(++i);
  }
  // m collects every digit; `digits` counts significant ones (after leading zeros), `frac` those
  // after the point. Up to 15 significant digits m is exact and one multiply or divide by an exact
  // power of ten rounds correctly; longer mantissas go to Number().
  let m = 0, digits = 0, frac = 0, any = false;
  while (i < end && c >= 48 && c <= 57) {
    m = m * 10 + (c - 48);
    if (m > 0) digits++;
    any = true;
    c = s.charCodeAt(++i);
  }
  if (i < end && c === 46) {
    c = s.charCodeAt(++i);
    while (i < end && c >= 48 && c <= 57) {
      m = m * 10 + (c - 48);
      if (m > 0) digits++;
      frac++;
      any = true;
      c = s.charCodeAt(++i);
    }
  }
  if (!any) return NaN;
  let e = 0;
  if (i < end && (c === 101 || c === 69)) {
    c = s.charCodeAt(++i);
    let eneg = false;
    if (c === 45 || c === 43) {
      eneg = c === 45;
      c = s.charCodeAt(++i);
    }
    let ed = false;
    while (i < end && c >= 48 && c <= 57) {
      e = e * 10 + (c - 48);
      ed = true;
      c = s.charCodeAt(++i);
    }
    if (!ed) return NaN;
    if (eneg) e = -e;
  }
  if (i !== end) return NaN;
  if (digits > 15) return Number(s.slice(start, end));
  const p = e - frac;
  let v: number;
  if (p >= 0 && p <= 22) v = m * POW10[p]!;
  else if (p < 0 && p >= -22) v = m / POW10[-p]!;
  else v = Number(s.slice(start, end));
  return neg ? -v : v;
}

function channelCode(r: Reader): number {
  for (let k = 0; k < 6; k++) if (r.is(CHANNEL_NAMES[k]!)) return k;
  return r.fail(`unknown channel "${r.shown()}" (expected one of ${CHANNEL_NAMES.join(', ')})`);
}

/** Parses BVH text. `file` names the file in error messages. */
export function parseBvh(text: string, file = 'BVH'): Bvh {
  const r = new Reader(text, file);
  if (!r.next() || !r.is('HIERARCHY')) r.fail(`expected "HIERARCHY" at the start of the file${r.end > r.start ? `, got "${r.shown()}"` : ''}`);
  const joints: BvhJoint[] = [];
  let channelCount = 0;
  if (!r.next() || !r.is('ROOT')) r.fail(`expected "ROOT" after HIERARCHY${r.end > r.start ? `, got "${r.shown()}"` : ''}`);
  const names = new Set<string>();

  // Reads a joint's name, "{", OFFSET and CHANNELS (after its ROOT or JOINT keyword) and adds it.
  const openJoint = (parent: number): number => {
    const line = r.line;
    // The name is the rest of the line: 3ds Max Biped names hold spaces ("Bip01 L Thigh"). A "{"
    // on the same line opens the joint.
    let name = r.restOfLine().trim();
    let opened = false;
    if (name.endsWith('{')) {
      name = name.slice(0, -1).trimEnd();
      opened = true;
    }
    if (name === '') r.fail('expected a joint name after ROOT or JOINT');
    if (name.length > MAX_NAME) r.fail(`a joint name of ${name.length} characters is too long (at most ${MAX_NAME}): "${echo(name)}"`);
    if (names.has(name)) r.fail(`duplicate joint name "${name}"`);
    names.add(name);
    if (!opened) r.expect('{', `after joint "${name}"`);
    r.expect('OFFSET', `in joint "${name}"`);
    const offset: [number, number, number] = [r.offset('OFFSET x'), r.offset('OFFSET y'), r.offset('OFFSET z')];
    if (!r.next()) r.fail(`unexpected end of file in joint "${name}"`);
    if (!r.is('CHANNELS')) r.fail(`joint "${name}" has no CHANNELS (expected "CHANNELS" after its OFFSET, got "${r.shown()}")`);
    const count = r.number(`the channel count of joint "${name}"`);
    if (!Number.isInteger(count) || count < 1 || count > 6) r.fail(`joint "${name}": expected 1 to 6 channels, got ${count}`);
    const channels = new Uint8Array(count);
    let seen = 0;
    for (let k = 0; k < count; k++) {
      if (!r.next()) r.fail(`unexpected end of file: expected ${count} channel names for joint "${name}", got ${k}`);
      if (r.is('JOINT') || r.is('End') || r.is('}') || r.is('{')) r.fail(`joint "${name}": expected ${count} channel names, got ${k}`);
      const code = channelCode(r);
      if (seen & (1 << code)) r.fail(`joint "${name}": channel ${CHANNEL_NAMES[code]} appears twice`);
      seen |= 1 << code;
      channels[k] = code;
    }
    joints.push({ name, parent, offset, channels, channelStart: channelCount, endSite: null, line });
    channelCount += count;
    return joints.length - 1;
  };

  // Iterative descent over an explicit stack of open joints (any depth; no recursion): each
  // "{...}" holds OFFSET, CHANNELS, then children and End Sites.
  const open: number[] = [openJoint(-1)];
  while (open.length > 0) {
    const index = open[open.length - 1]!;
    const joint = joints[index]!;
    const name = joint.name;
    if (!r.next()) r.fail(`unexpected end of file: joint "${name}" (line ${joint.line}) is not closed with "}"`);
    if (r.is('}')) {
      open.pop();
    } else if (r.is('JOINT')) {
      open.push(openJoint(index));
    } else if (r.is('End')) {
      r.expect('Site', 'after "End"');
      r.expect('{', 'after "End Site"');
      r.expect('OFFSET', 'in End Site');
      const site: [number, number, number] = [r.offset('End Site x'), r.offset('End Site y'), r.offset('End Site z')];
      r.expect('}', 'closing End Site');
      if (joint.endSite === null) joint.endSite = site;
    } else if (r.is('CHANNELS')) {
      r.fail(`joint "${name}": a second CHANNELS line`);
    } else if (r.is('ROOT')) {
      r.fail('a second ROOT is not supported (expected one skeleton)');
    } else {
      r.fail(`joint "${name}": expected "JOINT", "End Site" or "}", got "${r.shown()}"`);
    }
  }

  if (!r.next()) r.fail('unexpected end of file: expected "MOTION"');
  if (r.is('ROOT')) r.fail('a second ROOT is not supported (expected one skeleton)');
  if (!r.is('MOTION')) r.fail(`expected "MOTION", got "${r.shown()}"`);
  if (!r.next() || !(r.is('Frames:') || r.is('Frames'))) r.fail(`expected "Frames:" after MOTION${r.end > r.start ? `, got "${r.shown()}"` : ''}`);
  if (r.is('Frames')) r.expect(':', 'after "Frames"');
  const declared = r.number('the frame count after "Frames:"');
  const framesLine = r.line;
  if (!Number.isInteger(declared) || declared < 1) r.fail(`expected a positive whole frame count, got ${r.shown()}`);
  r.expect('Frame', 'after the frame count ("Frame Time:")');
  if (!r.next() || !(r.is('Time:') || r.is('Time'))) r.fail('expected "Frame Time:"');
  if (r.is('Time')) r.expect(':', 'after "Frame Time"');
  const frameTime = r.number('the frame time (seconds) after "Frame Time:"');
  if (!(frameTime >= 1 / MAX_FPS && frameTime <= 1 / MIN_FPS)) {
    r.fail(`Frame Time ${r.shown()} s is out of range (${1 / MAX_FPS} to ${1 / MIN_FPS} s, ${MIN_FPS} to ${MAX_FPS} fps)`);
  }

  const { motion, frameCount } = readMotion(r, declared, channelCount);
  const warnings: string[] = [];
  if (frameCount !== declared) {
    warnings.push(`Burst.BVH: ${file}: line ${framesLine}: "Frames:" declares ${declared} frames, the motion has ${frameCount} rows; read ${frameCount}`);
  }
  if ((frameCount - 1) * frameTime > MAX_CLIP_SECONDS) {
    r.fail(`${frameCount} frames at a Frame Time of ${frameTime} s last ${((frameCount - 1) * frameTime).toFixed(1)} s, longer than ${MAX_CLIP_SECONDS} s`, framesLine);
  }
  return { file, joints, frameCount, frameTime, channelCount, motion, warnings };
}

/**
 * Reads the motion rows after the Frame Time value, channelCount numbers each, up to the end of the
 * text: the rows decide the frame count, not the `Frames:` header. The first allocation is bounded
 * by the text that is left (a row of n values takes at least 2n characters), so a huge declared
 * count with few rows allocates nothing big.
 */
function readMotion(r: Reader, declared: number, channelCount: number): { motion: Float32Array; frameCount: number } {
  const s = r.s;
  const n = s.length;
  let i = r.i;
  let line = r.line;
  // Skip to the end of the Frame Time line.
  while (i < n && s.charCodeAt(i) !== 10) {
    const c = s.charCodeAt(i);
    if (c !== 32 && c !== 9 && c !== 13) {
      const e = s.indexOf('\n', i);
      r.fail(`unexpected "${echo(s.slice(i, e < 0 ? n : e).trim())}" after the frame time`, line);
    }
    i++;
  }
  let rows = Math.max(1, Math.min(declared, MAX_CLIP_FRAMES, Math.floor((n - i) / (2 * channelCount)) + 1));
  let out = new Float32Array(rows * channelCount);
  let f = 0;
  let o = 0;
  while (i < n) {
    // i is at a '\n': start the next line.
    i++;
    line++;
    if (f === rows) {
      if (rows >= MAX_CLIP_FRAMES) r.fail(`more than ${MAX_CLIP_FRAMES} frames (the most a clip may hold)`, line);
      rows = Math.min(MAX_CLIP_FRAMES, rows * 2);
      const grown = new Float32Array(rows * channelCount);
      grown.set(out);
      out = grown;
    }
    let values = 0;
    for (;;) {
      let c = 0;
      while (i < n && ((c = s.charCodeAt(i)) === 32 || c === 9 || c === 13)) i++;
      if (i >= n || c === 10) break;
      const start = i;
      while (i < n && (c = s.charCodeAt(i)) !== 32 && c !== 9 && c !== 13 && c !== 10) i++;
      if (values === channelCount) {
        r.fail(`expected ${channelCount} values, got more ("${echo(s.slice(start, Math.min(i, start + 1000)))}" is value ${values + 1})`, line);
      }
      const v = parseNumber(s, start, i);
      if (!Number.isFinite(v)) r.fail(`value ${values + 1}: expected a finite number, got "${echo(s.slice(start, Math.min(i, start + 1000)))}"`, line);
      if (Math.abs(v) > FLOAT32_MAX) r.fail(`value ${values + 1}: ${s.slice(start, i)} is beyond the float32 range (at most ${FLOAT32_MAX.toPrecision(5)} in magnitude)`, line);
      out[o + values] = v;
      values++;
    }
    if (values === 0) continue; // blank line
    if (values !== channelCount) {
      if (i >= n) r.fail(`truncated motion: frame ${f + 1} of ${declared} ends after ${values} of ${channelCount} values`, line);
      r.fail(`expected ${channelCount} values, got ${values}`, line);
    }
    o += channelCount;
    f++;
  }
  if (f === 0) r.fail(`no motion: expected ${declared} rows of ${channelCount} values after "Frame Time:"`, line);
  return { motion: f === rows ? out : out.slice(0, f * channelCount), frameCount: f };
}
