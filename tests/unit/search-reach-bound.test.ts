/**
 * The reach term's node bound (reach.ts reachBoxes, reachTermBound) against the term itself: never
 * above it for any window of the node (the search is exact only if so), for targets all round and
 * from short to long, and at a leaf as tight as the least term over its windows (the reason the
 * node keeps several boxes rather than one); over a group of hand-over starts, the least of the
 * starts' bounds, bit for bit (reachGroupBound).
 */
import { describe, expect, it } from 'vitest';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import { loadShippedLibrary } from '../../src/core/motion/node-library.ts';
import { buildSearchDatabase } from '../../src/core/search/database.ts';
import { LEAF } from '../../src/core/search/feature-index.ts';
import { seededRandom } from '../../src/core/search/paper-library.ts';
import { REACH_BOXES, reachGroupBound, reachTerm, reachTermBound, type LocalReach } from '../../src/core/search/reach.ts';

describe('reach bound', async () => {
  const db = buildSearchDatabase(await loadShippedLibrary(), HUMANOID);
  const tree = db.features;
  const r = seededRandom(41);
  const targets: LocalReach[] = [];
  for (let k = 0; k < 12; k++) {
    const a = 2 * Math.PI * r(), len = 3 * r();
    const x = len * Math.cos(a), z = len * Math.sin(a);
    targets.push({ target: Float64Array.of(x, z), weight: 20 * r(), tolerance: 0.3 * r(), scale: Math.max(1, Math.hypot(x, z)) });
  }

  it('is a lower bound on the term of every window of every node', () => {
    let over = 0;
    let positive = 0;
    for (const q of targets) {
      for (let u = 0; u < tree.nodeCount; u++) {
        const b = reachTermBound(q, tree.reach, u, 0);
        if (b > 0) positive++;
        for (let k = tree.begin[u]!; k < tree.end[u]!; k++) if (b > reachTerm(q, db.reach, tree.window[k]!, 0)) over++;
      }
    }
    expect(over).toBe(0);
    // Not vacuous: most node bounds are above zero for these targets.
    expect(positive).toBeGreaterThan(tree.nodeCount * targets.length * 0.3);
  });

  it('over a group of starts is the least of their bounds, bit for bit', () => {
    // Targets turned by each start's heading, as localReach makes them: 22 starts.
    let positive = 0;
    let checked = 0;
    for (const base of targets) {
      const n = 22;
      const target = new Float64Array(2 * n);
      const h0 = 2 * Math.PI * r();
      for (let i = 0; i < n; i++) {
        const h = h0 + 0.1 * i * (r() - 0.3);
        const x = base.target[0]!, z = base.target[1]!;
        target[2 * i] = Math.cos(h) * x - Math.sin(h) * z;
        target[2 * i + 1] = Math.sin(h) * x + Math.cos(h) * z;
      }
      const q: LocalReach = { ...base, target };
      for (let u = 0; u < tree.nodeCount; u += 7) {
        for (const [a, e] of [[0, n], [0, 11], [11, 22], [5, 8], [3, 4]] as const) {
          let least = Infinity;
          for (let i = a; i < e; i++) least = Math.min(least, reachTermBound(q, tree.reach, u, i));
          expect(reachGroupBound(q, tree.reach, u, a, e)).toBe(least);
          checked++;
          if (least > 0) positive++;
        }
      }
    }
    expect(positive).toBeGreaterThan(checked * 0.2);
  });

  it('equals the least term over a leaf of at most REACH_BOXES windows, to rounding', () => {
    expect(LEAF).toBeLessThanOrEqual(REACH_BOXES);
    for (const q of targets) {
      for (let u = 0; u < tree.nodeCount; u++) {
        if (tree.child[u]! >= 0) continue;
        let least = Infinity;
        for (let k = tree.begin[u]!; k < tree.end[u]!; k++) least = Math.min(least, reachTerm(q, db.reach, tree.window[k]!, 0));
        expect(reachTermBound(q, tree.reach, u, 0)).toBeCloseTo(least, 6);
      }
    }
  });
});
