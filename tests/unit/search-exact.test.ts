/**
 * The fast search against the slow obvious one: the brute force evaluates D in full for every
 * window of the library (every frame with a whole window left) and every hand-over start. The fast
 * search must return the same best match, on the shipped library and on random queries.
 */
import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import { BODY_COUNT, BODY_FRAME_STRIDE, BODY_STRIDE } from '../../src/core/character/layout.ts';
import { loadShippedLibrary } from '../../src/core/motion/node-library.ts';
import { buildSearchDatabase } from '../../src/core/search/database.ts';
import type { SearchDatabase } from '../../src/core/search/database.ts';
import { paperSizeLibrary, seededRandom } from '../../src/core/search/paper-library.ts';
import type { SearchOptions, SearchQuery } from '../../src/core/search/query.ts';
import { decodeQueries } from '../../src/core/search/query-file.ts';
import { MotionSearcher } from '../../src/core/search/search.ts';
import type { SearchResult } from '../../src/core/search/search.ts';
import { moveFrames, syntheticClip, syntheticLibrary } from './search.fixture.ts';

function expectSameBest(fast: SearchResult, slow: SearchResult, skipsWork = false): void {
  expect(fast.best.clipName).toBe(slow.best.clipName);
  expect(fast.best.clipTime).toBe(slow.best.clipTime);
  expect(fast.best.handoverTime).toBe(slow.best.handoverTime);
  expect(fast.best.distance).toBeCloseTo(slow.best.distance, 9);
  // The brute force really evaluated every (window, hand-over start) pair.
  expect(slow.stats.evaluations).toBe(slow.stats.pairs);
  // And, on real motion, the fast one really skipped most of them.
  if (skipsWork) expect(fast.stats.evaluations).toBeLessThan(slow.stats.evaluations / 4);
}

/** A trajectory cut from the database at a random place, turned, moved and made noisy. */
function noisyCut(db: SearchDatabase, r: () => number, frames: number, noise: number): Float32Array {
  for (;;) {
    const c = Math.floor(r() * db.clipNames.length);
    const len = db.clipStart[c + 1]! - db.clipStart[c]!;
    if (len < frames) continue;
    const f = db.clipStart[c]! + Math.floor(r() * (len - frames + 1));
    const out = db.frames.slice(f * BODY_FRAME_STRIDE, (f + frames) * BODY_FRAME_STRIDE);
    moveFrames(out, (r() - 0.5) * 6, (r() - 0.5) * 8, (r() - 0.5) * 8);
    for (let k = 0; k < out.length; k += BODY_STRIDE) for (let j = 0; j < 3; j++) out[k + j]! += (r() - 0.5) * 2 * noise;
    return out;
  }
}

describe('fast search = brute force, synthetic library', () => {
  const lib = syntheticLibrary(8, 11, 3);
  for (const tol of [0, 1, 4]) {
    it(`random queries, unique tolerance ${tol}`, () => {
      const db = buildSearchDatabase(lib, HUMANOID, { uniqueTolerance: tol });
      const s = new MotionSearcher(db);
      const r = seededRandom(100 + tol);
      const cases: { q: SearchQuery; o: Partial<SearchOptions> }[] = [];
      for (let k = 0; k < 3; k++) {
        cases.push({ q: { bodies: syntheticClip('q', { seconds: 1.4, fps: 30, seed: 500 + k + 10 * tol }).bodies, rate: 30 }, o: {} });
        cases.push({ q: { bodies: noisyCut(db, r, 40, 0.03), rate: 30, contactEndTime: r() * 0.4 }, o: { alternatives: k } });
      }
      // Changed weights: per-body, support and window weights.
      const position = Array.from({ length: BODY_COUNT }, () => r() * 3);
      const orientation = Array.from({ length: BODY_COUNT }, () => r());
      const window = Array.from({ length: db.windowFrames }, (_, i) => (i === 3 ? 0 : 0.2 + r()));
      cases.push({ q: { bodies: noisyCut(db, r, 40, 0.05), rate: 30 }, o: { weights: { position, orientation, supportPosition: 6 } } });
      cases.push({ q: { bodies: noisyCut(db, r, 40, 0.05), rate: 30 }, o: { weights: { window } } });
      cases.push({ q: { bodies: noisyCut(db, r, 40, 0.0), rate: 30 }, o: { alternatives: 0 } });
      for (const { q, o } of cases) expectSameBest(s.search(q, o), s.bruteForce(q, o));
    });
  }
});

describe('fast search = brute force, shipped library', async () => {
  const shipped = await loadShippedLibrary();
  const db = buildSearchDatabase(shipped, HUMANOID);
  const s = new MotionSearcher(db);

  it('windows cut from the shipped clips, moved and noisy', () => {
    const r = seededRandom(7);
    for (let k = 0; k < 5; k++) {
      const q: SearchQuery = { bodies: noisyCut(db, r, 40, 0.01 + 0.03 * r()), rate: 30, contactEndTime: 0.15 * k };
      expectSameBest(s.search(q), s.bruteForce(q), true);
    }
  });

  it('changed body, support and window weights, and a late end of contact', () => {
    const r = seededRandom(8);
    const position = Array.from({ length: BODY_COUNT }, () => 0.2 + 4 * r());
    const orientation = Array.from({ length: BODY_COUNT }, () => 2 * r());
    const window = Array.from({ length: db.windowFrames }, () => r());
    const q: SearchQuery = { bodies: noisyCut(db, r, 40, 0.02), rate: 30, contactEndTime: 0.4 };
    const o = { weights: { position, orientation, window, supportPosition: 8, supportOrientation: 0 }, alternatives: 2 };
    expectSameBest(s.search(q, o), s.bruteForce(q, o));
  });

  it('new performances made from the shipped clips (not in the library)', () => {
    const fresh = paperSizeLibrary(shipped, { count: 4, minSeconds: 1.4, maxSeconds: 2, seed: 4242 });
    for (const clip of fresh.clips) {
      const q: SearchQuery = { bodies: clip.bodies, rate: clip.fps };
      expectSameBest(s.search(q), s.bruteForce(q));
    }
  });
});

describe('fast search = brute force, queries the response pipeline really sent', async () => {
  // Simulation 1 of a standing recipient hit (scripts/record-search-queries.ts): far from every
  // clip, so the cut-off is high and the bounds work hardest.
  const recorded = decodeQueries(new Uint8Array(readFileSync(new URL('../fixtures/search-sim-queries.bin', import.meta.url))));
  const shipped = await loadShippedLibrary();
  const db = buildSearchDatabase(shipped, HUMANOID);
  const s = new MotionSearcher(db);

  it('the fixture holds kick, punch and spin-kick queries from 8 facings', () => {
    expect(recorded.length).toBeGreaterThanOrEqual(24);
    for (const a of ['kick', 'punch', 'spinkick']) expect(recorded.filter((r) => r.label.startsWith(`humanoid3d_${a} `)).length).toBeGreaterThanOrEqual(8);
  });

  it('same best match on a spread of them, skipping most of the work', () => {
    for (let k = 0; k < recorded.length; k += 7) {
      const { query, options } = recorded[k]!;
      expectSameBest(s.search(query, options), s.bruteForce(query, options), true);
    }
  });

  it('same best match with changed body weights and a narrow alternative band', () => {
    const r = seededRandom(21);
    const position = Array.from({ length: BODY_COUNT }, () => 0.2 + 3 * r());
    const orientation = Array.from({ length: BODY_COUNT }, () => r());
    for (const k of [3, 17]) {
      const { query } = recorded[k]!;
      const o = { weights: { position, orientation, supportPosition: 2 }, alternativeBand: 1.1, alternatives: 2 };
      expectSameBest(s.search(query, o), s.bruteForce(query, o));
    }
  });
});

describe('paper-size library', async () => {
  const shipped = await loadShippedLibrary();
  it('makes clips of 3 to 10 s from the real clips, no two alike, the same for a seed', () => {
    const a = paperSizeLibrary(shipped, { count: 8, seed: 5 });
    const b = paperSizeLibrary(shipped, { count: 8, seed: 5 });
    const c = paperSizeLibrary(shipped, { count: 8, seed: 6 });
    expect(a.clips.length).toBe(8);
    for (let i = 0; i < 8; i++) {
      const clip = a.clips[i]!;
      const seconds = (clip.frameCount - 1) / clip.fps;
      expect(seconds).toBeGreaterThanOrEqual(3 - 1 / 30);
      expect(seconds).toBeLessThanOrEqual(10 + 1 / 30);
      expect(clip.bodies).toEqual(b.clips[i]!.bodies);
      expect(clip.bodies.subarray(0, 112)).not.toEqual(c.clips[i]!.bodies.subarray(0, 112));
      for (let j = 0; j < i; j++) expect(clip.bodies.subarray(0, 112 * 30)).not.toEqual(a.clips[j]!.bodies.subarray(0, 112 * 30));
      // Made of shipped clips: the source names them.
      expect(clip.source).toMatch(/humanoid3d_|walker\//);
    }
  });
});

describe('fast search, whole results bit for bit', async () => {
  // Every field of the best match and of every alternative (clip, times, alignment, distance,
  // breakdown, reach, support), not only the best's place: the bounds decide the order in which
  // pairs are evaluated, and the answer must not depend on it.
  const recorded = decodeQueries(new Uint8Array(readFileSync(new URL('../fixtures/search-sim-queries.bin', import.meta.url))));
  const shipped = await loadShippedLibrary();
  const whole = (r: SearchResult) => ({ best: r.best, alternatives: r.alternatives });

  it('= brute force on recorded queries, on a quarter of the paper-size library', () => {
    const lib = paperSizeLibrary(shipped);
    const db = buildSearchDatabase({ clips: lib.clips.slice(0, 28) }, HUMANOID);
    const s = new MotionSearcher(db);
    let alternatives = 0;
    for (const k of [0, 7, 12, 19]) {
      const { query, options } = recorded[k]!;
      const fast = s.search(query, options);
      expect(whole(fast)).toEqual(whole(s.bruteForce(query, options)));
      alternatives += fast.alternatives.length;
    }
    // Not vacuous: the recorded options ask for ten alternatives.
    expect(alternatives).toBeGreaterThan(20);
  });

  it('the same as the search of b8520cc on every recorded query, shipped library, with its options and others', () => {
    // On the shipped library the brute force differs from the fast search in some alternatives
    // (17 of these 120 cases; the best is always the same): BestFew keeps one of two entries
    // closer than the separation, so a chain of three near ones in a clip ends by the order they
    // come in, frame order for the brute force, bound order for the fast search. The fast
    // search's results are pinned here instead: a hash of all of them, whole, as the search of
    // commit b8520cc gave them (regenerate it only for a change meant to change results).
    const db = buildSearchDatabase(shipped, HUMANOID);
    const s = new MotionSearcher(db);
    const r = seededRandom(77);
    const position = Array.from({ length: BODY_COUNT }, () => 0.2 + 3 * r());
    const orientation = Array.from({ length: BODY_COUNT }, () => r());
    const window = Array.from({ length: db.windowFrames }, () => 0.1 + r());
    const hash = createHash('sha256');
    let best = 0;
    let checked = 0;
    recorded.forEach(({ query, options }, k) => {
      const { reach: _, ...noReach } = query;
      const cases: [SearchQuery, Partial<SearchOptions>][] = [
        [query, options],
        [query, { ...options, weights: { position, orientation, supportPosition: 2 } }],
        [query, { ...options, weights: { window }, alternativeBand: 1.2, alternatives: 3 }],
        [noReach, { ...options, separation: 0.3 }],
        [query, {}],
      ];
      for (const [q, o] of cases) {
        const fast = s.search(q, o);
        hash.update(JSON.stringify(whole(fast)));
        // The best against the brute force's, on every sixth query (the brute force is slow).
        if (k % 6 === 0) {
          checked++;
          if (JSON.stringify(fast.best) === JSON.stringify(s.bruteForce(q, o).best)) best++;
        }
      }
    });
    expect(best).toBe(checked);
    expect(checked).toBe(20);
    expect(hash.digest('hex')).toBe('61f119838e461a08e269397023b6efd092d33228fe3ca3c199951957e4a67e2c');
  });
});
