/**
 * The feature bounds (feature-index.ts) against D itself: never above it (the search is exact only
 * if so), for a window's own features and for every tree node holding it, and tight on the
 * queries the response pipeline sends (the reason they exist), on the shipped library; a box
 * over several hand-over starts' features bounds D for each of them (boxBound); and the
 * tree holds every window once, in leaves of at most LEAF.
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import { BODY_FRAME_STRIDE } from '../../src/core/character/layout.ts';
import { loadShippedLibrary } from '../../src/core/motion/node-library.ts';
import { boundSlack } from '../../src/core/search/bounds.ts';
import { buildSearchDatabase } from '../../src/core/search/database.ts';
import { FEATURE_STRIDE, LEAF, boxBound, nodeBound, pointBound, windowFeatures } from '../../src/core/search/feature-index.ts';
import { seededRandom } from '../../src/core/search/paper-library.ts';
import { decodeQueries } from '../../src/core/search/query-file.ts';
import { DEFAULT_SEARCH_OPTIONS, handoverRange, prepareTrajectory } from '../../src/core/search/query.ts';
import { buildWeightTables } from '../../src/core/search/weights.ts';
import { ALIGN_STRIDE, alignmentOf, localizeWindow, windowCost } from '../../src/core/search/window.ts';

describe('feature bounds', async () => {
  const db = buildSearchDatabase(await loadShippedLibrary(), HUMANOID);
  const tree = db.features;
  const recorded = decodeQueries(new Uint8Array(readFileSync(new URL('../fixtures/search-sim-queries.bin', import.meta.url))));
  const L = db.windowFrames;
  const W = L * BODY_FRAME_STRIDE;
  const T = buildWeightTables(undefined, db.window);
  const slack = boundSlack(T.body, 1);
  // The nodes on the way from the root to each tree position (node ranges nest).
  const path = (pos: number): number[] => {
    const out = [0];
    for (let n = 0; tree.child[n]! >= 0; ) {
      const c = tree.child[n]!;
      n = pos < tree.end[c]! ? c : c + 1;
      out.push(n);
    }
    return out;
  };

  it('holds every window once, in leaves of at most LEAF', () => {
    const seen = new Uint8Array(db.frameCount);
    for (let k = 0; k < tree.window.length; k++) seen[tree.window[k]!]!++;
    let windows = 0;
    for (let c = 0; c < db.clipNames.length; c++) {
      for (let f = db.clipStart[c]!; f <= db.clipStart[c + 1]! - L; f++, windows++) expect(seen[f]).toBe(1);
    }
    expect(tree.window.length).toBe(windows);
    for (let n = 0; n < tree.nodeCount; n++) {
      const c = tree.child[n]!;
      if (c < 0) expect(tree.end[n]! - tree.begin[n]!).toBeLessThanOrEqual(LEAF);
      else expect([tree.begin[c], tree.end[c], tree.begin[c + 1], tree.end[c + 1]]).toEqual([tree.begin[n], tree.begin[c + 1], tree.end[c], tree.end[n]]);
    }
  });

  it('is a lower bound on D and most of it, window by window and node by node, on pipeline queries', () => {
    const r = seededRandom(5);
    const Q = new Float64Array(W);
    const A = new Float64Array(ALIGN_STRIDE);
    const U = new Float64Array(W);
    const QF = new Float64Array(FEATURE_STRIDE);
    let ratio = 0;
    let n = 0;
    for (const s of [0, 1]) {
      for (let k = 0; k < recorded.length; k += 5) {
        const { query } = recorded[k]!;
        const range = handoverRange(db, query.contactEndTime, DEFAULT_SEARCH_OPTIONS);
        const traj = prepareTrajectory(db, query, range);
        const f = range.first + Math.floor(r() * (range.last - range.first + 1));
        alignmentOf(traj, f * BODY_FRAME_STRIDE, A, 0);
        localizeWindow(traj, f, L, A, 0, Q, 0);
        windowFeatures(Q, 0, L, db.window, QF, 0);
        for (let t = 0; t < 40; t++) {
          const pos = Math.floor(r() * tree.window.length);
          const u = tree.window[pos]!;
          localizeWindow(db.frames, u, L, db.align, u * ALIGN_STRIDE, U, 0);
          // Foot s raised for the query only: the lower-bound table (weights.ts table 3s).
          const d = windowCost(Q, 0, U, 0, L, db.window, T.body, 3 * s * 32, Infinity);
          const lb = pointBound(QF, 0, tree, pos, T.body, 3 * s * 32, Infinity) - slack;
          expect(lb).toBeLessThanOrEqual(d);
          for (const node of path(pos)) expect(nodeBound(QF, 0, tree, node, T.body, 3 * s * 32, Infinity) - slack).toBeLessThanOrEqual(d);
          ratio += lb / d;
          n++;
        }
      }
    }
    // Tight (about 0.85 of D measured): what lets the search prune queries far from every clip.
    expect(ratio / n).toBeGreaterThan(0.7);
  });

  it('a box over consecutive hand-over starts bounds D for each of them, node by node; a point box is nodeBound', () => {
    const r = seededRandom(6);
    const A = new Float64Array(ALIGN_STRIDE);
    const U = new Float64Array(W);
    const G = 6;
    const Q = new Float64Array(G * W);
    const QF = new Float64Array(G * FEATURE_STRIDE);
    const mid = new Float64Array(FEATURE_STRIDE);
    const half = new Float64Array(FEATURE_STRIDE);
    const zero = new Float64Array(FEATURE_STRIDE);
    let checked = 0;
    let positive = 0;
    for (let k = 0; k < recorded.length; k += 3) {
      const { query } = recorded[k]!;
      const range = handoverRange(db, query.contactEndTime, DEFAULT_SEARCH_OPTIONS);
      const traj = prepareTrajectory(db, query, range);
      const f0 = range.first + Math.floor(r() * (range.last - range.first + 2 - G));
      for (let g = 0; g < G; g++) {
        alignmentOf(traj, (f0 + g) * BODY_FRAME_STRIDE, A, 0);
        localizeWindow(traj, f0 + g, L, A, 0, Q, g * W);
        windowFeatures(Q, g * W, L, db.window, QF, g * FEATURE_STRIDE);
      }
      // The group's box, as search.ts startTree makes it.
      for (let j = 0; j < FEATURE_STRIDE; j++) {
        let lo = Infinity;
        let hi = -Infinity;
        for (let g = 0; g < G; g++) {
          lo = Math.min(lo, QF[g * FEATURE_STRIDE + j]!);
          hi = Math.max(hi, QF[g * FEATURE_STRIDE + j]!);
        }
        mid[j] = (lo + hi) / 2;
        half[j] = Math.max(hi - mid[j]!, mid[j]! - lo) * (1 + 1e-12) + 1e-12;
      }
      for (let t = 0; t < 30; t++) {
        const pos = Math.floor(r() * tree.window.length);
        const u = tree.window[pos]!;
        localizeWindow(db.frames, u, L, db.align, u * ALIGN_STRIDE, U, 0);
        for (const node of path(pos)) {
          const lb = boxBound(mid, 0, half, 0, tree, node, T.body, 0, Infinity) - slack;
          for (let g = 0; g < G; g++) {
            expect(lb).toBeLessThanOrEqual(windowCost(Q, g * W, U, 0, L, db.window, T.body, 0, Infinity));
            const one = nodeBound(QF, g * FEATURE_STRIDE, tree, node, T.body, 0, Infinity);
            expect(boxBound(QF, g * FEATURE_STRIDE, zero, 0, tree, node, T.body, 0, Infinity)).toBe(one);
            expect(lb).toBeLessThanOrEqual(one);
          }
          checked++;
          if (lb > 0) positive++;
        }
      }
    }
    expect(checked).toBeGreaterThan(1000);
    // Not vacuous: most of these bounds are above zero.
    expect(positive).toBeGreaterThan(checked / 2);
  });

  it('is a lower bound on D for random weights and a window close to the query', () => {
    const r = seededRandom(8);
    const table = new Float64Array(32);
    const Q = new Float64Array(W);
    const U = new Float64Array(W);
    const QF = new Float64Array(FEATURE_STRIDE);
    for (let t = 0; t < 200; t++) {
      const pos = Math.floor(r() * tree.window.length);
      const u = tree.window[pos]!;
      // The next frame's window, localised to this one's root: close, but not the same.
      localizeWindow(db.frames, u + L >= db.frameCount ? u : u + 1, L, db.align, u * ALIGN_STRIDE, Q, 0);
      windowFeatures(Q, 0, L, db.window, QF, 0);
      localizeWindow(db.frames, u, L, db.align, u * ALIGN_STRIDE, U, 0);
      for (let c = 0; c < 32; c++) table[c] = r() * 3;
      const d = windowCost(Q, 0, U, 0, L, db.window, table, 0, Infinity);
      const lb = pointBound(QF, 0, tree, pos, table, 0, Infinity) - boundSlack(Float64Array.from({ length: 128 }, (_, i) => table[i % 32]!), 1);
      expect(lb).toBeLessThanOrEqual(d);
    }
  });
});
