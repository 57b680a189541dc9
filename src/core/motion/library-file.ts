/**
 * The Burst motion library file (.burstlib): a small header, then raw little-endian Float32 data,
 * loadable without text parsing, in Node and in the browser.
 *
 * Layout (all integers u32 little-endian, offsets in bytes from the start of the file):
 *   0   magic "BURSTLIB" (8 ASCII bytes)
 *   8   version (2; version 1 files, which lack the checksum, are still read)
 *   12  clip count C
 *   16  pose stride (floats a frame; must be POSE_STRIDE = 67)
 *   20  body frame stride (must be BODY_FRAME_STRIDE = 112)
 *   24  flags: bit 0 set = body transforms are stored after the poses
 *   28  data offset D (a multiple of 16)
 *   32  clip table, C entries of 24 bytes: frame count (u32), clip flags (u32, bit 0 = mirrored),
 *       fps (f64), name length (u32, bytes of UTF-8), source length (u32)
 *   32 + 24 C   the UTF-8 strings: name 0, source 0, name 1, source 1, ...; zero padding up to D
 *   D   poses of clip 0, clip 1, ... (frameCount * 67 floats each, frame-major, layout.ts), then,
 *       when flag bit 0 is set, the body transforms of clip 0, clip 1, ... (frameCount * 112 floats)
 *   end - 4   version 2 only: CRC-32 (crc32.ts) of every byte before it, u32
 * When body transforms are absent, parseLibrary computes them by forward kinematics.
 *
 * What loading checks (and writing refuses), each with the file, the clip and the field named: the
 * checksum; fps within [MIN_FPS, MAX_FPS], at most MAX_CLIP_FRAMES frames and MAX_CLIP_SECONDS
 * (limits.ts); names of at most MAX_CLIP_NAME bytes; every pose and stored body transform finite,
 * within 100 km of the origin, with unit quaternions (validate.ts).
 */
import { HUMANOID } from '../character/humanoid.ts';
import { BODY_FRAME_STRIDE, POSE_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import type { Clip, MotionLibrary } from './clip.ts';
import { bodyTransformsOf } from './fk.ts';
import { echo } from '../echo.ts';
import { crc32 } from './crc32.ts';
import { MAX_CLIP_FRAMES, MAX_CLIP_SECONDS, MAX_FPS, MIN_FPS } from './limits.ts';
import { bodyFault, poseFault } from './validate.ts';

export const LIBRARY_MAGIC = 'BURSTLIB';
export const LIBRARY_VERSION = 2;
/** Longest clip name or source, bytes of UTF-8. */
export const MAX_CLIP_NAME = 1024;
/** File name extension of library files. */
export const LIBRARY_EXTENSION = '.burstlib';
const HEADER_BYTES = 32;
const ENTRY_BYTES = 24;
const FLAG_BODIES = 1;
const CLIP_MIRRORED = 1;
const CHECKSUM_BYTES = 4;

/** The fault of a clip's fps and frame count against limits.ts, or null. */
function lengthFault(fps: number, frameCount: number): string | null {
  if (!(fps >= MIN_FPS && fps <= MAX_FPS)) return `fps ${fps} is out of range (${MIN_FPS} to ${MAX_FPS})`;
  if (frameCount < 1) return `expected at least 1 frame, got ${frameCount}`;
  if (frameCount > MAX_CLIP_FRAMES) return `${frameCount} frames, more than ${MAX_CLIP_FRAMES} (the most a clip may hold)`;
  if ((frameCount - 1) / fps > MAX_CLIP_SECONDS) return `${frameCount} frames at ${fps} fps last longer than ${MAX_CLIP_SECONDS} s`;
  return null;
}

const littleEndian = new Uint8Array(new Uint16Array([1]).buffer)[0] === 1;

export interface SerializeOptions {
  /** Store body transforms too (bigger file, no FK at load). Default false. */
  bodies?: boolean;
}

/**
 * Serialises a library to the bytes of a .burstlib file, version 2 (a new Uint8Array the caller
 * owns). Refuses (`Burst.Library: clip "NAME": ...`) a clip that loading would refuse.
 */
export function serializeLibrary(lib: MotionLibrary, options: SerializeOptions = {}): Uint8Array {
  const withBodies = options.bodies ?? false;
  const enc = new TextEncoder();
  const names = lib.clips.map((c) => enc.encode(c.name));
  const sources = lib.clips.map((c) => enc.encode(c.source));
  const seen = new Set<string>();
  let stringBytes = 0;
  let floats = 0;
  lib.clips.forEach((c, i) => {
    const fail = (what: string): never => {
      throw new Error(`Burst.Library: clip "${echo(c.name)}": ${what}`);
    };
    if (seen.has(c.name)) throw new Error(`Burst.Library: clip ${i}: duplicate name "${echo(c.name)}"`);
    seen.add(c.name);
    if (names[i]!.length > MAX_CLIP_NAME) fail(`a name of ${names[i]!.length} bytes is too long (at most ${MAX_CLIP_NAME})`);
    if (sources[i]!.length > MAX_CLIP_NAME) fail(`a source of ${sources[i]!.length} bytes is too long (at most ${MAX_CLIP_NAME})`);
    const length = lengthFault(c.fps, c.frameCount);
    if (length !== null) fail(length);
    if (c.poses.length !== c.frameCount * POSE_STRIDE) {
      fail(`poses hold ${c.poses.length} floats, expected ${c.frameCount} * ${POSE_STRIDE}`);
    }
    if (withBodies && c.bodies.length !== c.frameCount * BODY_FRAME_STRIDE) {
      fail(`bodies hold ${c.bodies.length} floats, expected ${c.frameCount} * ${BODY_FRAME_STRIDE}`);
    }
    const pose = poseFault(c.poses, c.frameCount);
    if (pose !== null) fail(pose);
    const body = withBodies ? bodyFault(c.bodies, c.frameCount) : null;
    if (body !== null) fail(body);
    stringBytes += names[i]!.length + sources[i]!.length;
    floats += c.frameCount * (POSE_STRIDE + (withBodies ? BODY_FRAME_STRIDE : 0));
  });
  const tableEnd = HEADER_BYTES + ENTRY_BYTES * lib.clips.length + stringBytes;
  const dataOffset = Math.ceil(tableEnd / 16) * 16;
  const bytes = new Uint8Array(dataOffset + 4 * floats + CHECKSUM_BYTES);
  const view = new DataView(bytes.buffer);
  for (let k = 0; k < 8; k++) bytes[k] = LIBRARY_MAGIC.charCodeAt(k);
  view.setUint32(8, LIBRARY_VERSION, true);
  view.setUint32(12, lib.clips.length, true);
  view.setUint32(16, POSE_STRIDE, true);
  view.setUint32(20, BODY_FRAME_STRIDE, true);
  view.setUint32(24, withBodies ? FLAG_BODIES : 0, true);
  view.setUint32(28, dataOffset, true);
  let s = HEADER_BYTES + ENTRY_BYTES * lib.clips.length;
  lib.clips.forEach((c, i) => {
    const e = HEADER_BYTES + ENTRY_BYTES * i;
    view.setUint32(e, c.frameCount, true);
    view.setUint32(e + 4, c.mirrored ? CLIP_MIRRORED : 0, true);
    view.setFloat64(e + 8, c.fps, true);
    view.setUint32(e + 16, names[i]!.length, true);
    view.setUint32(e + 20, sources[i]!.length, true);
    bytes.set(names[i]!, s);
    s += names[i]!.length;
    bytes.set(sources[i]!, s);
    s += sources[i]!.length;
  });
  let o = dataOffset;
  const put = (a: Float32Array): void => {
    if (littleEndian) bytes.set(new Uint8Array(a.buffer, a.byteOffset, a.byteLength), o);
    else for (let k = 0; k < a.length; k++) view.setFloat32(o + 4 * k, a[k]!, true);
    o += a.byteLength;
  };
  for (const c of lib.clips) put(c.poses);
  if (withBodies) for (const c of lib.clips) put(c.bodies);
  view.setUint32(o, crc32(bytes, 0, o), true);
  return bytes;
}

export interface ParseOptions {
  /** Names the file in error messages. Default "library". */
  file?: string;
  /** Character for the forward kinematics when bodies are not stored. Default HUMANOID. */
  def?: CharacterDefinition;
}

/**
 * Parses the bytes of a .burstlib file into a MotionLibrary. Every clip owns fresh Float32Arrays
 * (copied out of `bytes`, so the caller may reuse or transfer its buffer). Throws
 * `Burst.Library: FILE: ...` naming what is wrong and where; nothing is returned on error.
 */
export function parseLibrary(bytes: Uint8Array | ArrayBuffer, options: ParseOptions = {}): MotionLibrary {
  const file = options.file ?? 'library';
  const b = bytes instanceof Uint8Array ? bytes : new Uint8Array(bytes);
  const fail = (what: string): never => {
    throw new Error(`Burst.Library: ${file}: ${what}`);
  };
  if (b.length < HEADER_BYTES) fail(`${b.length} bytes is too short for a header (${HEADER_BYTES} bytes)`);
  const view = new DataView(b.buffer, b.byteOffset, b.byteLength);
  let magic = '';
  for (let k = 0; k < 8; k++) magic += String.fromCharCode(b[k]!);
  if (magic !== LIBRARY_MAGIC) fail(`expected magic "${LIBRARY_MAGIC}", got "${magic.replace(/[^\x20-\x7e]/g, '?')}"`);
  const version = view.getUint32(8, true);
  if (version !== LIBRARY_VERSION && version !== 1) fail(`unsupported version ${version} (this reader knows versions 1 and ${LIBRARY_VERSION})`);
  const trailer = version >= 2 ? CHECKSUM_BYTES : 0;
  const count = view.getUint32(12, true);
  const poseStride = view.getUint32(16, true);
  const bodyStride = view.getUint32(20, true);
  if (poseStride !== POSE_STRIDE) fail(`pose stride ${poseStride}, expected ${POSE_STRIDE}`);
  if (bodyStride !== BODY_FRAME_STRIDE) fail(`body frame stride ${bodyStride}, expected ${BODY_FRAME_STRIDE}`);
  const withBodies = (view.getUint32(24, true) & FLAG_BODIES) !== 0;
  const dataOffset = view.getUint32(28, true);
  const tableEnd = HEADER_BYTES + ENTRY_BYTES * count;
  if (tableEnd > b.length) fail(`clip table of ${count} clips runs past the end (${b.length} bytes)`);
  if (dataOffset % 4 !== 0 || dataOffset > b.length) fail(`bad data offset ${dataOffset}`);
  const dec = new TextDecoder('utf-8', { fatal: true });
  let s = tableEnd;
  const heads: { frameCount: number; mirrored: boolean; fps: number; name: string; source: string }[] = [];
  let floats = 0;
  for (let i = 0; i < count; i++) {
    const e = HEADER_BYTES + ENTRY_BYTES * i;
    const frameCount = view.getUint32(e, true);
    const mirrored = (view.getUint32(e + 4, true) & CLIP_MIRRORED) !== 0;
    const fps = view.getFloat64(e + 8, true);
    const nl = view.getUint32(e + 16, true);
    const sl = view.getUint32(e + 20, true);
    if (nl > MAX_CLIP_NAME || sl > MAX_CLIP_NAME) fail(`clip ${i}: a name of ${nl} bytes or a source of ${sl} bytes is too long (at most ${MAX_CLIP_NAME})`);
    if (s + nl + sl > dataOffset) fail(`clip ${i}: its name and source run past the data offset ${dataOffset}`);
    let name: string, source: string;
    try {
      name = dec.decode(b.subarray(s, s + nl));
      source = dec.decode(b.subarray(s + nl, s + nl + sl));
    } catch {
      return fail(`clip ${i}: name or source is not valid UTF-8`);
    }
    s += nl + sl;
    const length = lengthFault(fps, frameCount);
    if (length !== null) fail(`clip ${i} ("${echo(name)}"): ${length}`);
    heads.push({ frameCount, mirrored, fps, name, source });
    floats += frameCount * (POSE_STRIDE + (withBodies ? BODY_FRAME_STRIDE : 0));
  }
  const need = dataOffset + 4 * floats + trailer;
  if (b.length !== need) fail(`expected ${need} bytes for ${count} clips, got ${b.length}${b.length < need ? ' (truncated)' : ''}`);
  let o = dataOffset;
  const take = (n: number): Float32Array => {
    const a = new Float32Array(n);
    if (littleEndian) new Uint8Array(a.buffer).set(b.subarray(o, o + 4 * n));
    else for (let k = 0; k < n; k++) a[k] = view.getFloat32(o + 4 * k, true);
    o += 4 * n;
    return a;
  };
  const posesOf = heads.map((h) => take(h.frameCount * POSE_STRIDE));
  const bodiesOf = withBodies ? heads.map((h) => take(h.frameCount * BODY_FRAME_STRIDE)) : null;
  const names = new Set<string>();
  heads.forEach((h, i) => {
    if (names.has(h.name)) fail(`clip ${i}: duplicate name "${echo(h.name)}"`);
    names.add(h.name);
    const pose = poseFault(posesOf[i]!, h.frameCount);
    if (pose !== null) fail(`clip "${echo(h.name)}": ${pose}`);
    const body = bodiesOf ? bodyFault(bodiesOf[i]!, h.frameCount) : null;
    if (body !== null) fail(`clip "${echo(h.name)}": ${body}`);
  });
  // The checksum last: a fault that the checks above can name is named; any other change is damage.
  if (trailer > 0) {
    const stored = view.getUint32(b.length - trailer, true);
    const actual = crc32(b, 0, b.length - trailer);
    if (stored !== actual) {
      const hex = (v: number) => v.toString(16).padStart(8, '0');
      fail(`checksum ${hex(stored)} in the last 4 bytes does not match the contents (${hex(actual)}): the file is damaged or truncated`);
    }
  }
  const clips: Clip[] = heads.map((h, i) => {
    const poses = posesOf[i]!;
    return {
      name: h.name,
      fps: h.fps,
      frameCount: h.frameCount,
      mirrored: h.mirrored,
      source: h.source,
      poses,
      bodies: bodiesOf ? bodiesOf[i]! : bodyTransformsOf(options.def ?? HUMANOID, poses, h.frameCount),
    };
  });
  return { clips };
}

/** The clip called `name`, or undefined. */
export function findClip(lib: MotionLibrary, name: string): Clip | undefined {
  return lib.clips.find((c) => c.name === name);
}

/**
 * Merges libraries into one, their clips in order: e.g. a user's own clips after the shipped ones,
 * `mergeLibraries([shipped, own], ['the shipped library', 'my-library'])`. Clip names must be
 * unique across them: a name in two of them throws `Burst.Library: clip "NAME" is in both A
 * (source ...) and B (source ...)`, A and B from `names` (default "library 1", "library 2", ...).
 * The clips are shared, not copied.
 */
export function mergeLibraries(libs: MotionLibrary[], names: string[] = []): MotionLibrary {
  const seen = new Map<string, { clip: Clip; lib: number }>();
  const clips: Clip[] = [];
  const nameOf = (i: number) => names[i] ?? `library ${i + 1}`;
  libs.forEach((l, i) => {
    for (const c of l.clips) {
      const other = seen.get(c.name);
      if (other) {
        const where = other.lib === i ? `twice in ${nameOf(i)}` : `in both ${nameOf(other.lib)}`;
        throw new Error(
          `Burst.Library: clip "${echo(c.name)}" is ${where} (source ${echo(other.clip.source, 200)}) and ` +
            `${other.lib === i ? 'again' : nameOf(i)} (source ${echo(c.source, 200)}); rename one`,
        );
      }
      seen.set(c.name, { clip: c, lib: i });
      clips.push(c);
    }
  });
  return { clips };
}
