/**
 * Records the search queries the response pipeline really sends (simulation 1 of a standing
 * recipient being hit) into tests/fixtures/search-sim-queries.bin (query-file.ts format), for the
 * search benchmark and the exactness tests. Kick, punch and spin kick, each from 8 facings, with
 * the shipped library, the real physics module and the default response options; every burst of
 * a response (later hits included) is one query, its bodies resampled to the search rate as the
 * search itself does (so the stored frames are exactly those it reads).
 *
 *   npx tsx scripts/record-search-queries.ts [OUT]
 */
import { writeFileSync } from 'node:fs';
import { HUMANOID } from '../src/core/character/humanoid.ts';
import { BODY_FRAME_STRIDE } from '../src/core/character/layout.ts';
import { loadShippedLibrary } from '../src/core/motion/node-library.ts';
import { LocalPhysics, LocalSearch } from '../src/core/response/local.ts';
import { computeResponse, type SearchService } from '../src/core/response/pipeline.ts';
import { encodeQueries, type RecordedQuery } from '../src/core/search/query-file.ts';
import type { SearchOptions, SearchQuery } from '../src/core/search/query.ts';
import { resampleBodies } from '../src/core/search/resample.ts';

const out = process.argv[2] ?? new URL('../tests/fixtures/search-sim-queries.bin', import.meta.url).pathname;
const ATTACKS = ['humanoid3d_kick', 'humanoid3d_punch', 'humanoid3d_spinkick'];
const FACINGS_DEG = [0, 45, 90, 135, 180, 225, 270, 315];

const library = await loadShippedLibrary();
const physics = await LocalPhysics.load(HUMANOID);
const local = new LocalSearch(library, HUMANOID);
const recorded: RecordedQuery[] = [];
let label = '';
let burst = 0;
const search: SearchService = {
  query(q: SearchQuery, o?: Partial<SearchOptions>) {
    // Kept at the search rate: exactly the frames the search reads (prepareTrajectory resamples
    // the same way), half the size of the 60 Hz record.
    const src = Float32Array.from(q.bodies);
    const rate = local.database.rate;
    const bodies = q.rate === rate ? src : resampleBodies(src, src.length / BODY_FRAME_STRIDE, q.rate, rate);
    // With its reach target: the pipeline's queries carry one, and the search's pruning works with it.
    recorded.push({ label: `${label} burst ${burst++}`, query: { bodies, rate, contactEndTime: q.contactEndTime ?? 0, ...(q.reach ? { reach: q.reach } : {}) }, options: { ...(o ?? {}) } });
    return local.query(q, o);
  },
};
const ctx = { character: HUMANOID, library, physics, search, searchWindowFrames: local.database.windowFrames, searchRate: local.database.rate };
try {
  for (const attackerClip of ATTACKS) {
    for (const facingDeg of FACINGS_DEG) {
      label = `${attackerClip} facing ${facingDeg}`;
      burst = 0;
      const r = await computeResponse(ctx, { attackerClip, recipientClip: 'humanoid3d_walk', recipientHold: true, facingDeg });
      process.stderr.write(`${label}: contact ${r.contact}, ${burst} queries\n`);
    }
  }
} finally {
  physics.free();
}
const bytes = encodeQueries(recorded);
writeFileSync(out, bytes);
process.stderr.write(`wrote ${recorded.length} queries, ${bytes.length} bytes, to ${out}\n`);
