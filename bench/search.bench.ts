/**
 * The motion search (paper section 3): query time on the shipped library and on a library of the
 * paper's size (110 clips of 3 to 10 s made from the shipped clips by the seeded generator in
 * src/core/search/paper-library.ts), how the time grows with the library, and the exact fast
 * search against the brute force over every window, measured side by side on the same queries.
 *
 * Queries are 1.3 s trajectories (hand-over starts 0.1 to 1.0 s, the paper's range): half are cut
 * from the library, turned, moved and made noisy (2 cm); half are new performances made from the
 * shipped clips by the same generator with another seed (not in the library). Figures are medians
 * over the queries of each query's median over REPS runs.
 *
 * simulatedQueries: the queries the response pipeline really sends (simulation 1 of a standing
 * recipient hit by a kick, a punch or a spin kick from 8 facings, every burst, with the reach
 * target it sends; recorded by scripts/record-search-queries.ts into
 * tests/fixtures/search-sim-queries.bin). They match no clip closely, so the cut-off stays high and
 * the pruning works hardest there.
 */
import { readFileSync } from 'node:fs';
import { HUMANOID } from '../src/core/character/humanoid.ts';
import { BODY_FRAME_STRIDE, BODY_STRIDE } from '../src/core/character/layout.ts';
import type { MotionLibrary } from '../src/core/motion/clip.ts';
import { loadShippedLibrary } from '../src/core/motion/node-library.ts';
import { buildSearchDatabase } from '../src/core/search/database.ts';
import type { SearchDatabase } from '../src/core/search/database.ts';
import { paperSizeLibrary, seededRandom } from '../src/core/search/paper-library.ts';
import type { SearchQuery } from '../src/core/search/query.ts';
import { decodeQueries } from '../src/core/search/query-file.ts';
import type { RecordedQuery } from '../src/core/search/query-file.ts';
import { MotionSearcher } from '../src/core/search/search.ts';

const REPS = 5;
const QUERY_FRAMES = 40;

function median(xs: number[]): number {
  const s = [...xs].sort((a, b) => a - b);
  const m = s.length >> 1;
  return s.length % 2 ? s[m]! : (s[m - 1]! + s[m]!) / 2;
}

const round = (x: number, d = 3) => Math.round(x * 10 ** d) / 10 ** d;

/** Trajectories cut from the database, turned, moved and made noisy. */
function cutQueries(db: SearchDatabase, count: number, seed: number): SearchQuery[] {
  const r = seededRandom(seed);
  const out: SearchQuery[] = [];
  while (out.length < count) {
    const c = Math.floor(r() * db.clipNames.length);
    const len = db.clipStart[c + 1]! - db.clipStart[c]!;
    if (len < QUERY_FRAMES) continue;
    const f = db.clipStart[c]! + Math.floor(r() * (len - QUERY_FRAMES + 1));
    const b = db.frames.slice(f * BODY_FRAME_STRIDE, (f + QUERY_FRAMES) * BODY_FRAME_STRIDE);
    const yaw = (r() - 0.5) * 2 * Math.PI;
    const cy = Math.cos(yaw), sy = Math.sin(yaw), sh = Math.sin(yaw / 2), ch = Math.cos(yaw / 2);
    const dx = (r() - 0.5) * 6, dz = (r() - 0.5) * 6;
    for (let k = 0; k < b.length; k += BODY_STRIDE) {
      const x = b[k]!, z = b[k + 2]!;
      b[k] = cy * x + sy * z + dx + (r() - 0.5) * 0.04;
      b[k + 1] = b[k + 1]! + (r() - 0.5) * 0.04;
      b[k + 2] = -sy * x + cy * z + dz + (r() - 0.5) * 0.04;
      const qx = b[k + 3]!, qy = b[k + 4]!, qz = b[k + 5]!, qw = b[k + 6]!;
      b[k + 3] = ch * qx + sh * qz;
      b[k + 4] = ch * qy + sh * qw;
      b[k + 5] = ch * qz - sh * qx;
      b[k + 6] = ch * qw - sh * qy;
    }
    out.push({ bodies: b, rate: db.rate });
  }
  return out;
}

/** New performances of the shipped clips, not in any library here. */
function freshQueries(shipped: MotionLibrary, count: number, seed: number): SearchQuery[] {
  const lib = paperSizeLibrary(shipped, { count, minSeconds: 1.4, maxSeconds: 1.6, seed });
  return lib.clips.map((c) => ({ bodies: c.bodies, rate: c.fps }));
}

function timeQueries(s: MotionSearcher, queries: SearchQuery[]): { median: number; max: number; evaluations: number } {
  const per: number[] = [];
  const evals: number[] = [];
  for (const q of queries) {
    const runs: number[] = [];
    for (let k = 0; k < REPS; k++) {
      const t = performance.now();
      const r = s.search(q);
      runs.push(performance.now() - t);
      if (k === 0) evals.push(r.stats.evaluations);
    }
    per.push(median(runs));
  }
  return { median: median(per), max: Math.max(...per), evaluations: median(evals) };
}

/** Median and 95th percentile over the recorded queries of each one's median over REPS runs. */
function timeRecorded(s: MotionSearcher, recs: RecordedQuery[]): { queryMs: number; queryMsP95: number; queries: number; evaluationsMedian: number } {
  const per: number[] = [];
  const evals: number[] = [];
  for (const r of recs) {
    const runs: number[] = [];
    for (let k = 0; k < REPS; k++) {
      const t = performance.now();
      const res = s.search(r.query, r.options);
      runs.push(performance.now() - t);
      if (k === 0) evals.push(res.stats.evaluations);
    }
    per.push(median(runs));
  }
  const sorted = [...per].sort((a, b) => a - b);
  const p95 = sorted[Math.min(sorted.length - 1, Math.ceil(0.95 * sorted.length) - 1)]!;
  return { queryMs: round(median(per)), queryMsP95: round(p95), queries: recs.length, evaluationsMedian: median(evals) };
}

function describeDb(db: SearchDatabase, buildMs: number) {
  return {
    clips: db.clipNames.length,
    frames: db.frameCount,
    windows: db.windowCount,
    uniqueFrames: db.clusterCount,
    seconds: round(db.frameCount / db.rate, 1),
    buildMs: round(buildMs, 1),
  };
}

export default async function searchBench(): Promise<object> {
  const shipped = await loadShippedLibrary();
  let t = performance.now();
  const shippedDb = buildSearchDatabase(shipped, HUMANOID);
  const shippedBuild = performance.now() - t;
  const shippedSearch = new MotionSearcher(shippedDb);
  const fresh = freshQueries(shipped, 6, 9001);
  const shippedQueries = [...cutQueries(shippedDb, 6, 1), ...fresh];
  timeQueries(shippedSearch, shippedQueries.slice(0, 2)); // warm-up
  const sq = timeQueries(shippedSearch, shippedQueries);
  const recorded = decodeQueries(new Uint8Array(readFileSync(new URL('../tests/fixtures/search-sim-queries.bin', import.meta.url))));
  const sSim = timeRecorded(shippedSearch, recorded);

  const paperLib = paperSizeLibrary(shipped);
  t = performance.now();
  const paperDb = buildSearchDatabase(paperLib, HUMANOID);
  const paperBuild = performance.now() - t;
  const paperSearch = new MotionSearcher(paperDb);
  const cut = cutQueries(paperDb, 6, 2);
  const paperQueries = [...cut, ...fresh];
  const pq = timeQueries(paperSearch, paperQueries);
  const pqCut = timeQueries(paperSearch, cut);
  const pqFresh = timeQueries(paperSearch, fresh);
  const pSim = timeRecorded(paperSearch, recorded);

  // Brute force against the fast search, same queries, side by side.
  const sideBySide = [cut[0]!, cut[1]!, fresh[0]!, fresh[1]!];
  const brute: number[] = [];
  const fast: number[] = [];
  let agree = 0;
  for (const q of sideBySide) {
    let t0 = performance.now();
    const b = paperSearch.bruteForce(q);
    brute.push(performance.now() - t0);
    const runs: number[] = [];
    let f = paperSearch.search(q);
    for (let k = 0; k < REPS; k++) {
      t0 = performance.now();
      f = paperSearch.search(q);
      runs.push(performance.now() - t0);
    }
    fast.push(median(runs));
    if (f.best.clip === b.best.clip && f.best.clipTime === b.best.clipTime && f.best.handoverTime === b.best.handoverTime) agree++;
  }

  // Growth with the library: the first n clips of the paper-size library.
  // Queries: cut from the first 10 clips (in every library of the series) and new performances.
  const scaling: object[] = [];
  const first10 = buildSearchDatabase({ clips: paperLib.clips.slice(0, 10) }, HUMANOID);
  const scaleQueries = [...cutQueries(first10, 4, 3), ...fresh.slice(0, 4)];
  for (const n of [10, 20, 40, 80, 110]) {
    const db = n === 110 ? paperDb : n === 10 ? first10 : buildSearchDatabase({ clips: paperLib.clips.slice(0, n) }, HUMANOID);
    const s = new MotionSearcher(db);
    const m = timeQueries(s, scaleQueries).median;
    scaling.push({ clips: n, frames: db.frameCount, uniqueFrames: db.clusterCount, queryMs: round(m) });
  }

  return {
    shipped: {
      queryMs: round(sq.median),
      queryMsMax: round(sq.max),
      evaluationsMedian: sq.evaluations,
      simulatedQueries: sSim,
      ...describeDb(shippedDb, shippedBuild),
    },
    paperSize110: {
      queryMs: round(pq.median),
      queryMsMax: round(pq.max),
      queryMsCutQueries: round(pqCut.median),
      queryMsNewPerformances: round(pqFresh.median),
      evaluationsMedian: pq.evaluations,
      simulatedQueries: pSim,
      pairsPerQuery: paperDb.windowCount * 28,
      targetMs: 10,
      ...describeDb(paperDb, paperBuild),
    },
    scaling,
    bruteForceMs: round(median(brute), 1),
    fastMsSameQueries: round(median(fast)),
    speedupOverBruteForce: round(median(brute) / median(fast), 1),
    bruteForceAgrees: `${agree}/${sideBySide.length}`,
  };
}
