/**
 * The search database: every clip of a motion library resampled once to the search rate, with the
 * per-frame data the search reads (alignment records, support foot, reach), the feature index
 * that bounds its windows (feature-index.ts) and the unique-frame index.
 *
 * Unique-frame index (paper section 3): within each clip, window starts are scanned in order; a
 * start is KEPT when its window differs from the window of the current kept start by more than
 * `uniqueTolerance` (D with the default body weights, both feet raised, the database's window
 * weights); otherwise it joins the kept start's cluster. A cluster is thus an interval of starts
 * (the paper's "surrounding interval") and stores, per body, the largest window distance of a
 * member to its kept start (its radius). The search itself bounds windows with the feature index,
 * which needs no tolerance and groups like windows wherever they are in the library; the clusters
 * count the library's unique frames (reported as uniqueFrames).
 *
 * Layout: `frames` holds all clips back to back, frame-major, BODY_FRAME_STRIDE float32s a frame
 * (layout.ts), clip c at frames clipStart[c] .. clipStart[c+1]-1 (search-rate frame indices).
 * Everything is owned by the database; the search only reads it.
 */
import { BODY_COUNT, BODY_FRAME_STRIDE, BODY_STRIDE, SUPPORT_BODIES } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import type { MotionLibrary } from '../motion/clip.ts';
import { buildFeatureTree } from './feature-index.ts';
import type { FeatureTree } from './feature-index.ts';
import { resampleBodies } from './resample.ts';
import { frameComXZ, windowReach } from './reach.ts';
import { ALIGN_STRIDE, alignmentOf, localizeWindow, windowBodyDistances } from './window.ts';
import { DEFAULT_WINDOW_FLOOR, DEFAULT_WINDOW_FRAMES, buildWeightTables, quadraticWindowWeights } from './weights.ts';
import { MAX_CLIP_FRAMES, MAX_CLIP_SECONDS, MAX_FPS, MIN_FPS } from '../motion/limits.ts';

export interface DatabaseOptions {
  /** Search rate, Hz (default 30, the paper's contact-check rate). */
  rate: number;
  /** Window length in search frames (default 10: 0.333 s at 30 Hz). */
  windowFrames: number;
  /** Floor added to the quadratic window weight before normalising (default 0.02). */
  windowFloor: number;
  /** Unique-frame tolerance, in units of D (weighted metres; default 0.5). 0 keeps every start. */
  uniqueTolerance: number;
}

export const DEFAULT_DATABASE_OPTIONS: DatabaseOptions = {
  rate: 30,
  windowFrames: DEFAULT_WINDOW_FRAMES,
  windowFloor: DEFAULT_WINDOW_FLOOR,
  uniqueTolerance: 0.5,
};

export interface SearchDatabase {
  rate: number;
  windowFrames: number;
  /** The database's window weights (weights.ts quadraticWindowWeights), windowFrames values. */
  window: Float64Array;
  uniqueTolerance: number;
  clipNames: string[];
  /** Each clip's own frame rate and frame count, as given. */
  clipFps: Float64Array;
  clipSourceFrames: Int32Array;
  /** clipCount + 1 offsets into the search-rate frames. */
  clipStart: Int32Array;
  /** Clip index of each frame. */
  clipOf: Int32Array;
  /** frameCount * BODY_FRAME_STRIDE float32s, all clips back to back. */
  frames: Float32Array;
  frameCount: number;
  /** frameCount * ALIGN_STRIDE: cos h, sin h, sin(h/2), cos(h/2), root x, root z (window.ts). */
  align: Float64Array;
  /**
   * frameCount * BODY_FRAME_STRIDE float64s: each frame localised to its own root (window.ts),
   * i.e. the first frame of the window starting there. Most evaluations of D end within it.
   */
  firstFrames: Float64Array;
  /** Per frame, 0 or 1: which of SUPPORT_BODIES is horizontally nearest the centre of mass. */
  support: Uint8Array;
  /** Number of window starts (frames with a whole window left in their clip). */
  windowCount: number;
  /** Unique-frame clusters: kept start (first member) and end (exclusive) of each interval. */
  clusterStart: Int32Array;
  clusterEnd: Int32Array;
  /** clusterCount * 2 * BODY_COUNT: per body, largest position then orientation window distance. */
  clusterRadius: Float64Array;
  clusterCount: number;
  /** Masses and centres of mass of the character, for the support-foot choice of queries. */
  bodyMass: Float64Array;
  /** BODY_COUNT * 3: centre of mass in each body frame, metres. */
  bodyCom: Float64Array;
  /**
   * frameCount * 2: the reach of the motion after each frame, in its own heading frame, metres
   * (reach.ts windowReach).
   */
  reach: Float64Array;
  /** The feature index over every window (feature-index.ts): the search's lower bounds. */
  features: FeatureTree;
}

const E = 'Burst.Search';
const _c = new Float64Array(2);

/**
 * Writes, for each of `count` frames of body transforms starting at frame `first`, which support
 * body is horizontally nearest the centre of mass (0 or 1, index into SUPPORT_BODIES) into out at oo.
 */
export function supportOfFrames(
  frames: ArrayLike<number>,
  first: number,
  count: number,
  mass: Float64Array,
  com: Float64Array,
  out: Uint8Array,
  oo: number,
): void {
  for (let f = 0; f < count; f++) {
    const fo = (first + f) * BODY_FRAME_STRIDE;
    frameComXZ(frames, fo, mass, com, _c, 0);
    const cx = _c[0]!;
    const cz = _c[1]!;
    let best = 0;
    let bestD = Infinity;
    for (let s = 0; s < SUPPORT_BODIES.length; s++) {
      const o = fo + SUPPORT_BODIES[s]! * BODY_STRIDE;
      const dx = frames[o]! - cx;
      const dz = frames[o + 2]! - cz;
      const d = dx * dx + dz * dz;
      if (d < bestD) {
        bestD = d;
        best = s;
      }
    }
    out[oo + f] = best;
  }
}

function checkOptions(o: DatabaseOptions): void {
  if (!(o.rate > 0) || !Number.isFinite(o.rate)) throw new Error(`${E}: options: rate must be > 0 Hz, got ${o.rate}`);
  if (!Number.isInteger(o.windowFrames) || o.windowFrames < 2) {
    throw new Error(`${E}: options: windowFrames must be a whole number >= 2, got ${o.windowFrames}`);
  }
  if (!(o.uniqueTolerance >= 0) || !Number.isFinite(o.uniqueTolerance)) {
    throw new Error(`${E}: options: uniqueTolerance must be a finite number >= 0, got ${o.uniqueTolerance}`);
  }
}

/**
 * Builds the search database of a library (copies and resamples it; the library is not kept).
 * Throws `Burst.Search: library: ...` for an empty library, a malformed clip, a value that is not
 * finite, or a library with no clip as long as one window.
 */
export function buildSearchDatabase(
  library: MotionLibrary,
  character: CharacterDefinition,
  options: Partial<DatabaseOptions> = {},
): SearchDatabase {
  const o: DatabaseOptions = { ...DEFAULT_DATABASE_OPTIONS, ...options };
  checkOptions(o);
  const clips = library.clips;
  if (clips.length === 0) throw new Error(`${E}: library: empty (no clips)`);
  if (character.bodies.length !== BODY_COUNT) {
    throw new Error(`${E}: character "${character.name}": expected ${BODY_COUNT} bodies, got ${character.bodies.length}`);
  }
  const L = o.windowFrames;
  const rate = o.rate;
  const names = new Set<string>();
  const resampled: Float32Array[] = [];
  const clipFps = new Float64Array(clips.length);
  const clipSourceFrames = new Int32Array(clips.length);
  const clipStart = new Int32Array(clips.length + 1);
  let total = 0;
  for (let c = 0; c < clips.length; c++) {
    const clip = clips[c]!;
    const where = `${E}: library: clip ${c} "${clip.name}"`;
    if (names.has(clip.name)) throw new Error(`${where}: the name is used twice`);
    names.add(clip.name);
    // The bounds of limits.ts: a clip built by hand (not through makeClip) must not make the
    // resampling below allocate without limit.
    if (!(clip.fps >= MIN_FPS && clip.fps <= MAX_FPS)) throw new Error(`${where}: fps must be from ${MIN_FPS} to ${MAX_FPS}, got ${clip.fps}`);
    if (!Number.isInteger(clip.frameCount) || clip.frameCount < 1 || clip.frameCount > MAX_CLIP_FRAMES) {
      throw new Error(`${where}: frameCount must be a whole number from 1 to ${MAX_CLIP_FRAMES}, got ${clip.frameCount}`);
    }
    if ((clip.frameCount - 1) / clip.fps > MAX_CLIP_SECONDS) {
      throw new Error(`${where}: ${((clip.frameCount - 1) / clip.fps).toFixed(0)} s long, more than ${MAX_CLIP_SECONDS} s`);
    }
    if (clip.bodies.length !== clip.frameCount * BODY_FRAME_STRIDE) {
      throw new Error(
        `${where}: bodies: expected ${clip.frameCount} * ${BODY_FRAME_STRIDE} = ${clip.frameCount * BODY_FRAME_STRIDE} floats, got ${clip.bodies.length}`,
      );
    }
    const bad = firstNonFinite(clip.bodies);
    if (bad >= 0) {
      const f = Math.floor(bad / BODY_FRAME_STRIDE);
      const b = Math.floor((bad % BODY_FRAME_STRIDE) / BODY_STRIDE);
      throw new Error(`${where}: frame ${f}, body ${b}: ${clip.bodies[bad]} is not a finite number`);
    }
    const r = resampleBodies(clip.bodies, clip.frameCount, clip.fps, rate);
    resampled.push(r);
    clipFps[c] = clip.fps;
    clipSourceFrames[c] = clip.frameCount;
    clipStart[c] = total;
    total += r.length / BODY_FRAME_STRIDE;
  }
  clipStart[clips.length] = total;
  const frames = new Float32Array(total * BODY_FRAME_STRIDE);
  const clipOf = new Int32Array(total);
  for (let c = 0; c < clips.length; c++) {
    frames.set(resampled[c]!, clipStart[c]! * BODY_FRAME_STRIDE);
    clipOf.fill(c, clipStart[c]!, clipStart[c + 1]!);
  }
  const align = new Float64Array(total * ALIGN_STRIDE);
  for (let f = 0; f < total; f++) alignmentOf(frames, f * BODY_FRAME_STRIDE, align, f * ALIGN_STRIDE);
  const firstFrames = new Float64Array(total * BODY_FRAME_STRIDE);
  for (let f = 0; f < total; f++) localizeWindow(frames, f, 1, align, f * ALIGN_STRIDE, firstFrames, f * BODY_FRAME_STRIDE);
  const bodyMass = new Float64Array(BODY_COUNT);
  const bodyCom = new Float64Array(3 * BODY_COUNT);
  for (let b = 0; b < BODY_COUNT; b++) {
    const d = character.bodies[b]!;
    bodyMass[b] = d.mass;
    bodyCom.set(d.com, 3 * b);
  }
  const support = new Uint8Array(total);
  supportOfFrames(frames, 0, total, bodyMass, bodyCom, support, 0);

  const window = quadraticWindowWeights(L, o.windowFloor);
  const index = buildUniqueIndex(frames, align, clipStart, L, window, o.uniqueTolerance);
  if (index.windowCount === 0) {
    throw new Error(
      `${E}: library: no clip is as long as one window (${L} frames at ${rate} Hz = ${((L - 1) / rate).toFixed(3)} s)`,
    );
  }
  const reach = windowReach(frames, align, ALIGN_STRIDE, clipStart, rate, bodyMass, bodyCom);
  return {
    rate,
    windowFrames: L,
    window,
    uniqueTolerance: o.uniqueTolerance,
    clipNames: clips.map((c) => c.name),
    clipFps,
    clipSourceFrames,
    clipStart,
    clipOf,
    frames,
    frameCount: total,
    align,
    firstFrames,
    support,
    ...index,
    bodyMass,
    bodyCom,
    reach,
    features: buildFeatureTree({ frames, align, clipStart, windowFrames: L, window, reach }),
  };
}

function firstNonFinite(a: Float32Array): number {
  for (let i = 0; i < a.length; i++) if (!Number.isFinite(a[i]!)) return i;
  return -1;
}

function buildUniqueIndex(
  frames: Float32Array,
  align: Float64Array,
  clipStart: Int32Array,
  L: number,
  window: Float64Array,
  tolerance: number,
): Pick<SearchDatabase, 'windowCount' | 'clusterStart' | 'clusterEnd' | 'clusterRadius' | 'clusterCount'> {
  // The index's own weights: the defaults with both feet raised (table 1: query foot 0, candidate foot 1).
  const tables = buildWeightTables(undefined, window);
  const to = 1 * 2 * BODY_COUNT;
  const W = L * BODY_FRAME_STRIDE;
  const kept = new Float64Array(W);
  const cand = new Float64Array(W);
  const dist = new Float64Array(2 * BODY_COUNT);
  const starts: number[] = [];
  const ends: number[] = [];
  const radii: number[] = [];
  const radius = new Float64Array(2 * BODY_COUNT);
  let windowCount = 0;
  for (let c = 0; c + 1 < clipStart.length; c++) {
    const first = clipStart[c]!;
    const lastStart = clipStart[c + 1]! - L;
    let keptStart = -1;
    for (let s = first; s <= lastStart; s++) {
      windowCount++;
      if (keptStart >= 0) {
        localizeWindow(frames, s, L, align, s * ALIGN_STRIDE, cand, 0);
        windowBodyDistances(kept, 0, cand, 0, L, window, dist, 0);
        let d = 0;
        for (let b = 0; b < 2 * BODY_COUNT; b++) d += tables.body[to + b]! * dist[b]!;
        if (d <= tolerance) {
          for (let b = 0; b < 2 * BODY_COUNT; b++) if (dist[b]! > radius[b]!) radius[b] = dist[b]!;
          continue;
        }
        ends.push(s);
        for (let b = 0; b < 2 * BODY_COUNT; b++) radii.push(radius[b]!);
      }
      keptStart = s;
      starts.push(s);
      radius.fill(0);
      localizeWindow(frames, s, L, align, s * ALIGN_STRIDE, kept, 0);
    }
    if (keptStart >= 0) {
      ends.push(lastStart + 1);
      for (let b = 0; b < 2 * BODY_COUNT; b++) radii.push(radius[b]!);
    }
  }
  return {
    windowCount,
    clusterStart: Int32Array.from(starts),
    clusterEnd: Int32Array.from(ends),
    clusterRadius: Float64Array.from(radii),
    clusterCount: starts.length,
  };
}
