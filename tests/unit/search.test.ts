import { describe, expect, it } from 'vitest';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import { BODY_COUNT, BODY_FRAME_STRIDE, BODY_STRIDE, SUPPORT_BODIES } from '../../src/core/character/layout.ts';
import { centreOfMass } from '../../src/core/motion/fk.ts';
import { buildSearchDatabase } from '../../src/core/search/database.ts';
import { angleFromDot, headingOf } from '../../src/core/search/frame-math.ts';
import { resampleBodies, resampledFrameCount } from '../../src/core/search/resample.ts';
import { MotionSearcher, breakdownTotal } from '../../src/core/search/search.ts';
import { DEFAULT_POSITION_WEIGHTS, buildWeightTables, quadraticWindowWeights } from '../../src/core/search/weights.ts';
import { ALIGN_STRIDE, alignmentOf, localizeWindow, windowCost } from '../../src/core/search/window.ts';
import { moveFrames, syntheticClip, syntheticLibrary } from './search.fixture.ts';

const EPS = 1e-6;

function quatYawPitch(yaw: number, pitch: number): Float64Array {
  // yaw about +Y, then pitch about the body's +X: q = qy * qx
  const cy = Math.cos(yaw / 2), sy = Math.sin(yaw / 2);
  const cx = Math.cos(pitch / 2), sx = Math.sin(pitch / 2);
  return Float64Array.of(cy * sx, sy * cx, -sy * sx, cy * cx);
}

/** Cuts search-rate frames [start, start + n) of clip c out of a database, as a new array. */
function cut(db: ReturnType<typeof buildSearchDatabase>, c: number, start: number, n: number): Float32Array {
  const f = db.clipStart[c]! + start;
  if (f + n > db.clipStart[c + 1]!) throw new Error('test: cut past the clip');
  return db.frames.slice(f * BODY_FRAME_STRIDE, (f + n) * BODY_FRAME_STRIDE);
}

describe('window weights', () => {
  it('are quadratic, highest at the first frame, falling, and sum to 1', () => {
    const w = quadraticWindowWeights(10, 0.02);
    let sum = 0;
    for (let i = 0; i < 10; i++) {
      sum += w[i]!;
      if (i > 0) expect(w[i]!).toBeLessThan(w[i - 1]!);
      expect(w[i]!).toBeGreaterThan(0);
    }
    expect(sum).toBeCloseTo(1, 12);
    // Second differences of a quadratic are constant.
    const d2 = w[0]! - 2 * w[1]! + w[2]!;
    for (let i = 1; i + 2 < 10; i++) expect(w[i]! - 2 * w[i + 1]! + w[i + 2]!).toBeCloseTo(d2, 12);
  });
});

describe('heading', () => {
  it('is the yaw of a rotation about +Y', () => {
    for (const yaw of [0, 0.3, -1.2, 2.9, -3.0]) expect(headingOf(quatYawPitch(yaw, 0), 0)).toBeCloseTo(yaw, 9);
  });
  it('survives a tilted pelvis, up to lying face down', () => {
    for (const pitch of [0.5, 1.2, 1.55, Math.PI / 2, -Math.PI / 2]) {
      expect(headingOf(quatYawPitch(0.7, pitch), 0)).toBeCloseTo(0.7, 6);
    }
  });
  it('geodesic angle treats q and -q alike', () => {
    expect(angleFromDot(-1)).toBe(0);
    expect(angleFromDot(Math.cos(0.25))).toBeCloseTo(0.5, 12);
    expect(angleFromDot(-Math.cos(0.25))).toBeCloseTo(0.5, 12);
  });
});

describe('resampling', () => {
  it('keeps the source frames at the same rate and halves 60 fps to 30', () => {
    const clip = syntheticClip('a', { seconds: 1, fps: 60, seed: 3 });
    const same = resampleBodies(clip.bodies, clip.frameCount, 60, 60);
    expect(Array.from(same)).toEqual(Array.from(clip.bodies));
    const half = resampleBodies(clip.bodies, clip.frameCount, 60, 30);
    expect(half.length / BODY_FRAME_STRIDE).toBe(31);
    for (let k = 0; k < 31; k++) {
      for (let j = 0; j < BODY_FRAME_STRIDE; j++) expect(half[k * BODY_FRAME_STRIDE + j]).toBe(clip.bodies[2 * k * BODY_FRAME_STRIDE + j]);
    }
  });
  it('interpolates 16 fps onto 30 Hz with unit quaternions, between the neighbours', () => {
    const clip = syntheticClip('b', { seconds: 2, fps: 16, seed: 4 });
    expect(resampledFrameCount(clip.frameCount, 16, 30)).toBe(61);
    const r = resampleBodies(clip.bodies, clip.frameCount, 16, 30);
    for (let k = 0; k < 61; k++) {
      const s = (k / 30) * 16;
      const i0 = Math.floor(s);
      const i1 = Math.min(i0 + 1, clip.frameCount - 1);
      for (let b = 0; b < BODY_COUNT; b++) {
        const o = k * BODY_FRAME_STRIDE + b * BODY_STRIDE;
        const q = [r[o + 3]!, r[o + 4]!, r[o + 5]!, r[o + 6]!];
        expect(Math.hypot(...q)).toBeCloseTo(1, 5);
        for (let j = 0; j < 3; j++) {
          const a = clip.bodies[i0 * BODY_FRAME_STRIDE + b * BODY_STRIDE + j]!;
          const c = clip.bodies[i1 * BODY_FRAME_STRIDE + b * BODY_STRIDE + j]!;
          expect(r[o + j]!).toBeGreaterThanOrEqual(Math.min(a, c) - 1e-5);
          expect(r[o + j]!).toBeLessThanOrEqual(Math.max(a, c) + 1e-5);
        }
      }
    }
  });
});

describe('window distance D', () => {
  const clip = syntheticClip('c', { seconds: 2, fps: 30, seed: 5 });
  const L = 10;
  const win = quadraticWindowWeights(L);
  const tables = buildWeightTables(undefined, win);
  function localized(frames: Float32Array, start: number): Float64Array {
    const a = new Float64Array(ALIGN_STRIDE);
    alignmentOf(frames, start * BODY_FRAME_STRIDE, a, 0);
    const out = new Float64Array(L * BODY_FRAME_STRIDE);
    localizeWindow(frames, start, L, a, 0, out, 0);
    return out;
  }
  it('is zero between a window and a turned and moved copy (ground alignment)', () => {
    const moved = clip.bodies.slice();
    moveFrames(moved, 2.1, -3, 4.5);
    const d = windowCost(localized(clip.bodies, 7), 0, localized(moved, 7), 0, L, win, tables.body, 0, Infinity);
    expect(d).toBeLessThan(1e-4);
  });
  it('still counts height and tilt', () => {
    const lifted = clip.bodies.slice();
    for (let k = 0; k < lifted.length; k += BODY_STRIDE) lifted[k + 1]! += 0.1;
    const d = windowCost(localized(clip.bodies, 7), 0, localized(lifted, 7), 0, L, win, tables.body, 0, Infinity);
    // Every body 0.1 m higher for every frame: 0.1 * sum of position weights (foot 0 raised).
    let sw = 0;
    for (let b = 0; b < BODY_COUNT; b++) sw += tables.body[b]!;
    expect(d).toBeCloseTo(0.1 * sw, 4);
  });
  it('stops early only above the threshold, with a partial sum above it', () => {
    const a = localized(clip.bodies, 0);
    const b = localized(clip.bodies, 20);
    const full = windowCost(a, 0, b, 0, L, win, tables.body, 0, Infinity);
    const part = windowCost(a, 0, b, 0, L, win, tables.body, 0, full / 3);
    expect(part).toBeGreaterThan(full / 3);
    expect(part).toBeLessThanOrEqual(full + EPS);
    expect(windowCost(a, 0, b, 0, L, win, tables.body, 0, full)).toBeCloseTo(full, 12);
  });
  it('obeys the triangle inequality that the bounds rely on', () => {
    const w = [0, 9, 17, 33, 41].map((s) => localized(clip.bodies, s));
    for (const x of w) {
      for (const y of w) {
        for (const z of w) {
          const xy = windowCost(x, 0, y, 0, L, win, tables.body, 0, Infinity);
          const yz = windowCost(y, 0, z, 0, L, win, tables.body, 0, Infinity);
          const xz = windowCost(x, 0, z, 0, L, win, tables.body, 0, Infinity);
          expect(xz).toBeLessThanOrEqual(xy + yz + 1e-9);
        }
      }
    }
  });
});

describe('search database', () => {
  it('resamples every clip to 30 Hz and keeps fewer unique frames with a larger tolerance', () => {
    const lib = syntheticLibrary(4, 1);
    const db0 = buildSearchDatabase(lib, HUMANOID, { uniqueTolerance: 0 });
    const db1 = buildSearchDatabase(lib, HUMANOID, { uniqueTolerance: 2 });
    let frames = 0;
    for (const c of lib.clips) frames += resampledFrameCount(c.frameCount, c.fps, 30);
    expect(db0.frameCount).toBe(frames);
    expect(db0.clusterCount).toBe(db0.windowCount);
    expect(db1.clusterCount).toBeLessThan(db0.clusterCount);
    // Clusters tile the window starts of each clip.
    let covered = 0;
    for (let u = 0; u < db1.clusterCount; u++) covered += db1.clusterEnd[u]! - db1.clusterStart[u]!;
    expect(covered).toBe(db1.windowCount);
  });
  it('picks the foot horizontally nearest the centre of mass as the support body', () => {
    const clip = syntheticClip('d', { seconds: 2, fps: 30, seed: 6 });
    const db = buildSearchDatabase({ clips: [clip] }, HUMANOID);
    const com = new Float64Array(3);
    const seen = new Set<number>();
    for (let f = 0; f < db.frameCount; f++) {
      const o = f * BODY_FRAME_STRIDE;
      centreOfMass(HUMANOID, db.frames, com, o);
      const d = SUPPORT_BODIES.map((b) =>
        Math.hypot(db.frames[o + b * BODY_STRIDE]! - com[0]!, db.frames[o + b * BODY_STRIDE + 2]! - com[2]!),
      );
      const s = db.support[f]!;
      seen.add(s);
      expect(d[s]!).toBeLessThanOrEqual(d[1 - s]! + 1e-6);
    }
    // The synthetic motion sways: both feet take a turn.
    expect(seen.size).toBe(2);
  });
});

describe('search', () => {
  const lib = syntheticLibrary(6, 2, 4);
  const db = buildSearchDatabase(lib, HUMANOID, { uniqueTolerance: 1.5 });
  const searcher = new MotionSearcher(db);

  it('finds a window cut from the library, turned and moved, with its alignment', () => {
    // Trajectory frame k is clip frame 18 + k.
    const traj = cut(db, 2, 18, 41);
    moveFrames(traj, 1.3, 2.5, -1.5);
    const r = searcher.search({ bodies: traj, rate: 30 });
    expect(r.best.clipName).toBe('synthetic_2');
    // Any hand-over h pairs with clip time 0.6 + h; all give D = 0 up to float rounding.
    expect(r.best.clipTime - r.best.handoverTime).toBeCloseTo(0.6, 9);
    expect(r.best.distance).toBeLessThan(1e-3);
    expect(r.best.alignment.yaw).toBeCloseTo(1.3, 4);
    expect(r.best.alignment.x).toBeCloseTo(2.5, 3);
    expect(r.best.alignment.z).toBeCloseTo(-1.5, 3);
  });

  it('breaks the cost down by group, summing to the distance', () => {
    const q = syntheticClip('q', { seconds: 1.5, fps: 30, seed: 77 });
    const r = searcher.search({ bodies: q.bodies, rate: 30 });
    for (const m of [r.best, ...r.alternatives]) {
      expect(breakdownTotal(m.breakdown)).toBeCloseTo(m.distance, 9);
      expect(m.breakdown.support.position).toBeGreaterThan(0);
      expect(m.breakdown.trunk.position).toBeGreaterThan(0);
      expect(SUPPORT_BODIES).toContain(m.support.query);
      expect(SUPPORT_BODIES).toContain(m.support.clip);
    }
  });

  it('returns alternatives that are worse, distinct and within the band', () => {
    const q = syntheticClip('q2', { seconds: 1.5, fps: 30, seed: 78 });
    const r = searcher.search({ bodies: q.bodies, rate: 30 }, { alternatives: 5, alternativeBand: 3, separation: 0.5 });
    expect(r.alternatives.length).toBeGreaterThan(0);
    const all = [r.best, ...r.alternatives];
    for (let i = 1; i < all.length; i++) {
      expect(all[i]!.distance).toBeGreaterThanOrEqual(all[i - 1]!.distance);
      expect(all[i]!.distance).toBeLessThanOrEqual(3 * r.best.distance + EPS);
      for (let j = 0; j < i; j++) {
        if (all[i]!.clip === all[j]!.clip) expect(Math.abs(all[i]!.clipTime - all[j]!.clipTime)).toBeGreaterThanOrEqual(0.5 - EPS);
      }
    }
  });

  it('starts the hand-over no earlier than the end of contact, up to 0.25 s', () => {
    const q = syntheticClip('q3', { seconds: 1.5, fps: 30, seed: 79 });
    const a = searcher.search({ bodies: q.bodies, rate: 30, contactEndTime: 0.2 });
    expect(a.stats.handoverStarts).toBe(30 - 6 + 1);
    expect(a.best.handoverTime).toBeGreaterThanOrEqual(0.2 - EPS);
    const b = searcher.search({ bodies: q.bodies, rate: 30, contactEndTime: 0.6 });
    expect(b.stats.handoverStarts).toBe(30 - 8 + 1);
    const c = searcher.search({ bodies: q.bodies, rate: 30 });
    expect(c.stats.handoverStarts).toBe(30 - 3 + 1);
  });

  it('is deterministic and reads a 60 Hz query like the same motion at 30 Hz', () => {
    const q = syntheticClip('q4', { seconds: 1.5, fps: 60, seed: 80 });
    const a = searcher.search({ bodies: q.bodies, rate: 60 });
    const b = searcher.search({ bodies: q.bodies, rate: 60 });
    expect(b).toEqual(a);
    const q30 = resampleBodies(q.bodies, q.frameCount, 60, 30);
    const c = searcher.search({ bodies: q30, rate: 30 });
    expect(c.best).toEqual(a.best);
  });

  it('lets a query change the weights: zero limb weights ignore the limbs', () => {
    const q = syntheticClip('q5', { seconds: 1.5, fps: 30, seed: 81 });
    const position = DEFAULT_POSITION_WEIGHTS.map((w, b) => (b >= 4 ? 0 : w));
    const orientation = new Array(BODY_COUNT).fill(0);
    const r = searcher.search({ bodies: q.bodies, rate: 30 }, { weights: { position, orientation, supportPosition: 0, supportOrientation: 0 } });
    expect(r.best.breakdown.arms.position).toBe(0);
    expect(r.best.breakdown.legs.position).toBe(0);
    expect(r.best.breakdown.trunk.orientation).toBe(0);
    expect(r.best.breakdown.trunk.position).toBeGreaterThan(0);
  });
});
