/**
 * A game's hits (respondToImpulse) over a fixed grid, from the frames alone (./impulse-audit.ts):
 * a walker and a runner at two moments each, struck on the chest from the 8 horizontal directions
 * with 40, 90 and 150 N s, 96 hits. For each rule the median and the worst over the grid and the
 * count of hits that fail it; then the same grid with options.impulseLead 0.15 s (the reaction
 * delay's frames kept as simulation 2 makes them, so the stream delivers them before the search is
 * done), side by side, for what that costs.
 */
import { HUMANOID } from '../src/core/character/humanoid.ts';
import { loadShippedLibrary } from '../src/core/motion/node-library.ts';
import { LocalPhysics, LocalSearch } from '../src/core/response/local.ts';
import type { ResponseContext } from '../src/core/response/pipeline.ts';
import type { ResponseOptions } from '../src/core/response/options.ts';
import { auditImpulseGrid, describeHit, impulseFailures, impulseGrid, type ImpulseAudit } from './impulse-audit.ts';
import { median, RULES } from './quality-audit.ts';

const round = (v: number) => (Number.isFinite(v) ? Math.round(v * 100) / 100 : null);
const stats = (xs: number[]) => ({ median: round(median(xs)), max: round(Math.max(...xs)) });

function summary(audits: ImpulseAudit[]) {
  const fails = audits.map(impulseFailures);
  const rule = (name: keyof ReturnType<typeof impulseFailures>, figure: (a: ImpulseAudit) => number, text: string) => {
    const failing = audits.filter((_a, i) => fails[i]![name]).map((a) => `${describeHit(a.hit)} (${round(figure(a))}, ${a.clip})`);
    return { rule: text, ...stats(audits.map(figure)), fails: failing.length, failing };
  };
  return {
    transitionTime: stats(audits.map((a) => a.transitionTime)),
    rules: {
      pushAlong: rule('pushAlong', (a) => a.pushAlong, `the centre of mass farther along the impulse than without the hit ${RULES.pushTime} s after it (m)`),
      jointSpeed: rule('jointSpeed', (a) => a.peakJointSpeed, `no joint faster than ${RULES.maxJointSpeed} rad/s inside the transition unless the found clip or simulation 2 is (rad/s)`),
      rootSpeed: rule('rootSpeed', (a) => a.peakRootSpeed, `no root faster than ${RULES.maxRootSpeed} m/s inside the transition unless the found clip or simulation 2 is (m/s)`),
      groundPenetration: rule('groundPenetration', (a) => a.groundPenetrationCm, `no body more than ${RULES.maxGroundPenetrationCm} cm below the ground, whole result (cm)`),
      footSkate: rule('footSkate', (a) => a.footSkateCm, 'planted-foot slide in the transition, unless it is simulation 2\'s own slip, over 5 cm fails (cm)'),
      departure: rule('departure', (a) => a.departureCm, `the output's centre of mass within ${RULES.maxDepartureCm} cm of simulation 2's over the transition (cm)`),
      floating: rule('floating', (a) => a.floatCm, `where simulation 2 touches the ground, the output at most ${RULES.maxFloatCm} cm above it (cm)`),
    },
  };
}

export default async function impulsesBench(): Promise<object> {
  const library = await loadShippedLibrary();
  const physics = await LocalPhysics.load(HUMANOID);
  const search = new LocalSearch(library, HUMANOID);
  const ctx = (options: Partial<ResponseOptions>): ResponseContext => ({ character: HUMANOID, library, physics, search, searchWindowFrames: search.database.windowFrames, searchRate: search.database.rate, options });
  const t0 = performance.now();
  try {
    const grid = impulseGrid();
    const plain = summary(await auditImpulseGrid(ctx({}), grid));
    const lead = summary(await auditImpulseGrid(ctx({ impulseLead: 0.15 }), grid));
    const counts = (s: ReturnType<typeof summary>) => Object.fromEntries(Object.entries(s.rules).map(([k, v]) => [k, v.fails]));
    return {
      grid: 'humanoid3d_walk, humanoid3d_run at 0.3 and 0.6 s x chest impulses from 0..315 deg step 45 x {40, 90, 150} N s',
      responses: grid.length,
      ...plain,
      impulseLead: { option: 0.15, fails: counts(lead), transitionTime: lead.transitionTime, rules: lead.rules },
      wallSeconds: round((performance.now() - t0) / 1000),
    };
  } finally {
    physics.free();
  }
}
