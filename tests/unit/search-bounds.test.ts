/**
 * The per-component pivot bound (bounds.ts componentBound) against D itself: never above it (the
 * search is exact only if so), and tight on the queries the response pipeline sends (the reason
 * it exists), on the shipped library.
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import { BODY_FRAME_STRIDE } from '../../src/core/character/layout.ts';
import { loadShippedLibrary } from '../../src/core/motion/node-library.ts';
import { boundSlack, componentBound, fillComponentOrder } from '../../src/core/search/bounds.ts';
import { buildSearchDatabase } from '../../src/core/search/database.ts';
import { seededRandom } from '../../src/core/search/paper-library.ts';
import { decodeQueries } from '../../src/core/search/query-file.ts';
import { DEFAULT_SEARCH_OPTIONS, handoverRange, prepareTrajectory } from '../../src/core/search/query.ts';
import { buildWeightTables } from '../../src/core/search/weights.ts';
import { ALIGN_STRIDE, alignmentOf, localizeWindow, windowBodyDistances, windowCost } from '../../src/core/search/window.ts';

describe('per-component pivot bound', async () => {
  const db = buildSearchDatabase(await loadShippedLibrary(), HUMANOID);
  const recorded = decodeQueries(new Uint8Array(readFileSync(new URL('../fixtures/search-sim-queries.bin', import.meta.url))));
  const L = db.windowFrames;
  const W = L * BODY_FRAME_STRIDE;
  const np = db.pivots.count;
  const T = buildWeightTables(undefined, db.window);
  const comp = new Int32Array(32);
  const wc = new Float64Array(32);
  const key = new Float64Array(32);
  const mc = new Float64Array(32);
  const dist = new Float64Array(32);
  const Q = new Float64Array(W);
  const A = new Float64Array(ALIGN_STRIDE);
  const U = new Float64Array(W);
  const QU = new Float64Array(32 * np);
  const slack = boundSlack(T.body, 1);

  it('is a lower bound on D and most of it, on pipeline queries against random kept windows', () => {
    const r = seededRandom(5);
    let ratio = 0;
    let n = 0;
    for (const s of [0, 1]) {
      // Foot s raised for the query only: the lower-bound table (weights.ts table 3s).
      fillComponentOrder(T.body, 3 * s * 32, new Float64Array(32).fill(1), comp, wc, key);
      for (let k = 0; k < recorded.length; k += 5) {
        const { query } = recorded[k]!;
        const range = handoverRange(db, query.contactEndTime, DEFAULT_SEARCH_OPTIONS);
        const traj = prepareTrajectory(db, query, range);
        const f = range.first + Math.floor(r() * (range.last - range.first + 1));
        alignmentOf(traj, f * BODY_FRAME_STRIDE, A, 0);
        localizeWindow(traj, f, L, A, 0, Q, 0);
        for (let j = 0; j < np; j++) {
          windowBodyDistances(Q, 0, db.pivots.windows, j * W, L, db.window, dist, 0);
          for (let c = 0; c < 32; c++) QU[c * np + j] = dist[c]!;
        }
        for (let t = 0; t < 40; t++) {
          const u = Math.floor(r() * db.clusterCount);
          const us = db.clusterStart[u]!;
          localizeWindow(db.frames, us, L, db.align, us * ALIGN_STRIDE, U, 0);
          const d = windowCost(Q, 0, U, 0, L, db.window, T.body, 3 * s * 32, Infinity);
          const lb = componentBound(QU, 0, db.pivots.unit, u * 32 * np, np, comp, wc, Infinity, mc) - slack;
          expect(lb).toBeLessThanOrEqual(d);
          ratio += lb / d;
          n++;
        }
      }
    }
    // Tight (about 0.8 of D measured): what lets the search prune queries far from every clip.
    expect(ratio / n).toBeGreaterThan(0.6);
  });
});
