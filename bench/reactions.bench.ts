/**
 * Issue 11's reaction table on real reaction mocap (./reactions-audit.ts): the shipped library
 * plus ../shared/mocap, kick, punch and spin kick x 8 facings x strength {1, 2, 3} against the
 * shared guard stance. What each response found (clip, family, direction, from the frames), the
 * counts the issue asks for, and the search's cost on the pipeline's own queries over this library
 * against the shipped library alone (the same queries, timed side by side). Skipped, saying why,
 * where ../shared/mocap is absent.
 */
import { HUMANOID } from '../src/core/character/humanoid.ts';
import { loadShippedLibrary } from '../src/core/motion/node-library.ts';
import { LocalPhysics, LocalSearch } from '../src/core/response/local.ts';
import { computeResponse, type ResponseContext } from '../src/core/response/pipeline.ts';
import type { SearchOptions, SearchQuery } from '../src/core/search/query.ts';
import { blowSide, EXPECTED_SIDE, expectedSides, reactionGrid, reactionLibrary, readReaction, SHARED_MOCAP, sharedMocapFiles, type ReactionRow } from './reactions-audit.ts';

const median = (xs: number[]) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length === 0 ? NaN : s.length % 2 ? s[(s.length - 1) / 2]! : (s[s.length / 2 - 1]! + s[s.length / 2]!) / 2;
};
const p95 = (xs: number[]) => [...xs].sort((a, b) => a - b)[Math.min(xs.length - 1, Math.floor(0.95 * xs.length))]!;
const r2 = (v: number) => Math.round(v * 100) / 100;

export default async function reactionsBench(): Promise<object> {
  if (sharedMocapFiles().length === 0) return { skipped: `needs the shared reaction mocap at ${SHARED_MOCAP}, absent here` };
  const library = await reactionLibrary();
  const physics = await LocalPhysics.load(HUMANOID);
  const search = new LocalSearch(library, HUMANOID);
  const queries: { q: SearchQuery; o: Partial<SearchOptions> }[] = [];
  const ctx: ResponseContext = {
    character: HUMANOID, library, physics, searchWindowFrames: search.database.windowFrames, searchRate: search.database.rate,
    search: { query: (q, o) => (queries.push({ q: { ...q, bodies: q.bodies.slice() }, o: o ?? {} }), search.query(q, o)) },
    // BURST_OPTIONS (JSON): response options to measure, as the quality bench takes them.
    options: JSON.parse(process.env.BURST_OPTIONS ?? '{}'),
  };
  const rows: ReactionRow[] = [];
  try {
    for (const s of reactionGrid()) rows.push(readReaction(s, await computeResponse(ctx, s)));
  } finally {
    physics.free();
  }
  // The search alone on the queries the pipeline sent, this library against the shipped one.
  const shipped = new LocalSearch(await loadShippedLibrary(), HUMANOID);
  const withShared: number[] = [], shippedOnly: number[] = [], ratio: number[] = [];
  for (const { q, o } of queries) {
    let t = performance.now();
    search.querySync(q, o);
    const a = performance.now() - t;
    t = performance.now();
    shipped.querySync(q, o);
    const b = performance.now() - t;
    withShared.push(a);
    shippedOnly.push(b);
    ratio.push(a / b);
  }

  const hard = rows.filter((r) => r.strength === 3 && r.clip !== null);
  const light = rows.filter((r) => r.strength === 1 && r.clip !== null);
  const bySide: Record<string, { responses: number; expected: string; expectedFallOrStagger: number; families: Record<string, number> }> = {};
  for (const r of hard) {
    const side = blowSide(r.facingDeg);
    const e = (bySide[side] ??= { responses: 0, expected: `${EXPECTED_SIDE[side]} (at a diagonal facing, or the side the blow leans to)`, expectedFallOrStagger: 0, families: {} });
    e.responses++;
    e.families[r.family] = (e.families[r.family] ?? 0) + 1;
    if (r.family !== 'recover' && expectedSides(r.facingDeg).includes(r.side)) e.expectedFallOrStagger++;
  }
  const db = search.database;
  return {
    grid: `${rows.length} responses: kick, punch, spinkick x facings 0..315 step 45 x strength {1, 2, 3}, recipient Idle_Ready held at 0.5 s; library: the shipped clips + ${sharedMocapFiles().length} shared files and their mirrors`,
    rules: {
      hardFallOrStaggerAwayBySide: bySide,
      hardWithin60DegOfBlow: { count: hard.filter((r) => r.family !== 'recover' && r.fromBlowDeg <= 60).length, of: hard.length },
      lightFalls: { count: light.filter((r) => r.family === 'fall').length, of: light.length },
      lightRecovers: { count: light.filter((r) => r.family === 'recover').length, of: light.length },
      lightPelvisDropInTransitionM: { max: Math.round(Math.max(...light.map((r) => r.transitionDrop)) * 1000) / 1000, over12Cm: light.filter((r) => r.transitionDrop > 0.12).length, of: light.length },
      handoverTime: { median: r2(median(rows.filter((r) => r.clip).map((r) => r.handoverTime))), max: r2(Math.max(...rows.filter((r) => r.clip).map((r) => r.handoverTime))) },
      matchedSharedClip: { count: rows.filter((r) => r.clip !== null && !r.clip.startsWith('humanoid3d_') && !r.clip.startsWith('walker/')).length, of: rows.filter((r) => r.clip).length },
    },
    search: {
      library: { clips: db.clipNames.length, windows: db.windowCount, clusters: db.clusterCount },
      queries: queries.length,
      msP50: r2(median(withShared)),
      msP95: r2(p95(withShared)),
      shippedOnlyMsP50: r2(median(shippedOnly)),
      ratioToShippedP50: r2(median(ratio)),
    },
    table: rows.map((r) => `${r.strike} ${r.facingDeg} x${r.strength}: ${r.clip === null ? 'miss' : `${r.family} ${r.side} ${r.displacement.toFixed(2)} m (${r.fromBlowDeg.toFixed(0)} deg from the blow, ${r.blowNs.toFixed(0)} N s) -> ${r.clip} at ${r.clipTime.toFixed(2)} s, hand-over ${r.handoverTime.toFixed(2)} s`}`),
  };
}
