/**
 * The search's reach term (src/core/search/reach.ts): what a library window's reach is, that the
 * fast search stays exact for D plus the term, and that the term changes which clip is found.
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import { BODY_FRAME_STRIDE } from '../../src/core/character/layout.ts';
import { loadShippedLibrary } from '../../src/core/motion/node-library.ts';
import { buildSearchDatabase } from '../../src/core/search/database.ts';
import { decodeQueries } from '../../src/core/search/query-file.ts';
import { frameComXZ, REACH_HORIZON } from '../../src/core/search/reach.ts';
import { MotionSearcher, breakdownTotal } from '../../src/core/search/search.ts';
import type { SearchResult } from '../../src/core/search/search.ts';
import { syntheticClip } from './search.fixture.ts';

/** The same best match (the search is exact for its best; which alternatives survive the separation rule can depend on the order windows are met). */
function expectSame(fast: SearchResult, slow: SearchResult): void {
  const key = (m: SearchResult['best']) => `${m.clipName}@${m.clipTime.toFixed(4)}/${m.handoverTime.toFixed(4)}`;
  expect(key(fast.best)).toBe(key(slow.best));
  expect(fast.best.distance).toBeCloseTo(slow.best.distance, 9);
  expect(fast.best.reach).toBe(slow.best.reach);
  expect(slow.stats.evaluations).toBe(slow.stats.pairs);
}

describe('a window reach', () => {
  it('is the farthest horizontal displacement of the centre of mass over the horizon, in the frame heading', () => {
    // A straight walk at 0.8 m/s along the clip's heading, no turning: reach 1.6 m straight ahead
    // of each frame with a whole horizon left, less near the end.
    const clip = syntheticClip('w', { seconds: 4, fps: 30, seed: 3, speed: 0.8, turn: 0 });
    const db = buildSearchDatabase({ clips: [clip] }, HUMANOID);
    const c = new Float64Array(2);
    const frames = db.frameCount;
    const com = (f: number) => {
      frameComXZ(db.frames, f * BODY_FRAME_STRIDE, db.bodyMass, db.bodyCom, c, 0);
      return [c[0]!, c[1]!];
    };
    for (const f of [0, 20, 40]) {
      const g = f + REACH_HORIZON * 30;
      const [x0, z0] = com(f), [x1, z1] = com(g);
      // Length: the farthest point of a straight walk is the horizon's end.
      expect(Math.hypot(db.reach[2 * f]!, db.reach[2 * f + 1]!)).toBeCloseTo(Math.hypot(x1! - x0!, z1! - z0!), 6);
      expect(Math.hypot(db.reach[2 * f]!, db.reach[2 * f + 1]!)).toBeGreaterThan(1.2);
    }
    // The last frame of the clip has nothing ahead.
    expect(db.reach[2 * (frames - 1)]).toBe(0);
    // Near the end the reach shrinks with what is left.
    const late = frames - 10;
    expect(Math.hypot(db.reach[2 * late]!, db.reach[2 * late + 1]!)).toBeLessThan(0.5);
  });
});

describe('fast search = brute force with a reach target', async () => {
  const recorded = decodeQueries(new Uint8Array(readFileSync(new URL('../fixtures/search-sim-queries.bin', import.meta.url))));
  const shipped = await loadShippedLibrary();
  const db = buildSearchDatabase(shipped, HUMANOID);
  const s = new MotionSearcher(db);

  it('the same best match for targets in every direction and weights from light to dominant', () => {
    const targets: [number, number][] = [[0, 0], [1.2, 0], [0, -1.5], [-0.7, 0.7], [2.4, 1]];
    let k = 0;
    for (const reach of targets) {
      for (const [weight, tolerance] of [[4, 0], [20, 0.25], [200, 0.1]] as const) {
        const { query, options } = recorded[(k += 5) % recorded.length]!;
        const q = { ...query, reach: { reach, weight, tolerance } };
        const o = { ...options, alternatives: 4, alternativeBand: 3 };
        expectSame(s.search(q, o), s.bruteForce(q, o));
      }
    }
  });

  it('adds its term to the distance, on top of the pose distance by group', () => {
    const { query, options } = recorded[2]!;
    const r = s.search({ ...query, reach: { reach: [1.5, 0], weight: 20, tolerance: 0.25 } }, options);
    for (const m of [r.best, ...r.alternatives]) {
      expect(m.reach).toBeGreaterThanOrEqual(0);
      expect(breakdownTotal(m.breakdown) + m.reach).toBeCloseTo(m.distance, 9);
    }
    expect(s.search(query, options).best.reach).toBe(0);
  });

  it('finds motion that goes where the target says: a dominant term turns the match toward it', () => {
    const { query, options } = recorded[9]!;
    // The reach of the found window, turned into the world by the match's alignment yaw.
    const worldReach = (r: SearchResult) => {
      const c = db.clipNames.indexOf(r.best.clipName);
      const f = db.clipStart[c]! + Math.round(r.best.clipTime * db.rate);
      // Window-local reach (heading frame of the clip frame) -> world: the query window's heading
      // is the clip frame's heading plus the yaw; local = R(-h) world, so world = R(h) local.
      const h = Math.atan2(db.align[f * 6 + 1]!, db.align[f * 6]!) + r.best.alignment.yaw;
      const lx = db.reach[2 * f]!, lz = db.reach[2 * f + 1]!;
      return [Math.cos(h) * lx + Math.sin(h) * lz, -Math.sin(h) * lx + Math.cos(h) * lz] as const;
    };
    for (const target of [[1.5, 0], [-1.5, 0], [0, 1.5], [0, -1.5]] as [number, number][]) {
      const r = s.search({ ...query, reach: { reach: target, weight: 200, tolerance: 0.1 } }, options);
      const [x, z] = worldReach(r);
      // Within the term's tolerance of the target plus what D keeps: the same direction, most of the length.
      const cos = (x * target[0] + z * target[1]) / (Math.hypot(x, z) * 1.5);
      expect(cos).toBeGreaterThan(0.8);
      expect(Math.hypot(x, z)).toBeGreaterThan(0.9);
    }
  });

  it('refuses a malformed target, naming the field', () => {
    const { query } = recorded[0]!;
    expect(() => s.search({ ...query, reach: { reach: [Number.NaN, 0], weight: 1, tolerance: 0 } })).toThrow(/reach: reach: expected two finite numbers/);
    expect(() => s.search({ ...query, reach: { reach: [0, 0], weight: -1, tolerance: 0 } })).toThrow(/reach: weight: expected a finite number >= 0/);
  });
});
