/**
 * Issue 10's quality figures over the fixed grid, from the frames alone (./quality-audit.ts, the
 * same audit the grid test runs): kick, punch and spin kick x the 8 facings x {standing
 * (humanoid3d_walk held), walking (humanoid3d_walk playing)} x strength {1, 2}, 96 responses.
 * For each rule: the median and the worst over the grid and how many responses fail it. The
 * strength rule compares each strength-2 response with its strength-1 twin; the delay and friction
 * rules run the 48 strength-1 scenarios again at delay 0.1 and 0.3, and at friction 0.2 and 1.0.
 */
import { HUMANOID } from '../src/core/character/humanoid.ts';
import { loadShippedLibrary } from '../src/core/motion/node-library.ts';
import { LocalPhysics, LocalSearch } from '../src/core/response/local.ts';
import type { ResponseContext } from '../src/core/response/pipeline.ts';
import type { Scenario } from '../src/core/response/types.ts';
import { auditGrid, beforeMatches, GRID_STRIKES, median, ruleFailures, RULES, strengthFailure, strikeGrid, variantDifferenceCm, variantsAlike, type FrameAudit } from './quality-audit.ts';

const round = (v: number) => (Number.isFinite(v) ? Math.round(v * 100) / 100 : null);
const finite = (xs: number[]) => xs.filter(Number.isFinite);
const stats = (xs: number[]) => ({ median: round(median(xs)), min: round(Math.min(...finite(xs))), max: round(Math.max(...finite(xs))) });
const short = (clip: string) => clip.replace('humanoid3d_', '');

/** Count of failures, and per strike. */
/** The count of audits that fail, by strike, and which (strike, facing, standing or walking, strength). */
function failCount(audits: FrameAudit[], fails: (a: FrameAudit, i: number) => boolean): { fails: number; byStrike: Record<string, number>; failing: string[] } {
  const byStrike: Record<string, number> = Object.fromEntries(GRID_STRIKES.map((s) => [short(s), 0]));
  const failing: string[] = [];
  audits.forEach((a, i) => {
    if (!fails(a, i)) return;
    byStrike[short(a.scenario.attackerClip)]!++;
    failing.push(`${short(a.scenario.attackerClip)} ${a.scenario.facingDeg} ${a.scenario.recipientHold ? 'standing' : 'walking'} x${a.scenario.strength}`);
  });
  return { fails: failing.length, byStrike, failing };
}

export default async function qualityBench(): Promise<object> {
  const library = await loadShippedLibrary();
  const physics = await LocalPhysics.load(HUMANOID);
  const search = new LocalSearch(library, HUMANOID);
  // BURST_OPTIONS (JSON): response options to measure, as scripts/filmstrip.ts takes them
  const ctx: ResponseContext = { character: HUMANOID, library, physics, search, searchWindowFrames: search.database.windowFrames, searchRate: search.database.rate, options: JSON.parse(process.env.BURST_OPTIONS ?? '{}') };
  const t0 = performance.now();
  try {
    // The 48 strength-1 scenarios (standing then walking), and the same at strength 2.
    const base: Scenario[] = [...strikeGrid({ recipientHold: true }), ...strikeGrid({ recipientHold: false })];
    const soft = await auditGrid(ctx, base);
    const hard = await auditGrid(ctx, base.map((s) => ({ ...s, strength: 2 })));
    const all = [...soft, ...hard];
    const contact = all.filter((a) => a.contact);
    const rule = all.map(ruleFailures);
    const perResponse = (name: keyof (typeof rule)[number]) => failCount(all, (_a, i) => rule[i]![name] !== null);

    const pair = async (a: Partial<Scenario>, b: Partial<Scenario>) => {
      const x = await auditGrid(ctx, base.map((s) => ({ ...s, ...a })));
      const y = await auditGrid(ctx, base.map((s) => ({ ...s, ...b })));
      const d = x.map((v, i) => variantDifferenceCm(v, y[i]!));
      const alike = (i: number) => variantsAlike(d[i]!);
      // The rule as first written: the centre of mass and the foot slip alone.
      const comOrSlip = d.filter((v) => !(v.displacement > RULES.minVariantDifferenceCm || v.footSlip > RULES.minVariantDifferenceCm)).length;
      return {
        pairs: d.length,
        displacementDifferenceCm: stats(d.map((v) => v.displacement)),
        footSlipDifferenceCm: stats(d.map((v) => v.footSlip)),
        bodyDifferenceCm: stats(d.map((v) => v.body)),
        failsByCentreOfMassAndFootSlipAlone: comOrSlip,
        ...failCount(x, (_a, i) => alike(i)),
        // For the friction pair: where Coulomb's law lets friction 0.2 move the body more than the
        // rule asks, judged from the friction-1.0 variant's simulation 2 (y).
        physicallyPossible: (() => {
          const can = y.map((v) => v.frictionBoundCm > RULES.minVariantDifferenceCm);
          return { boundCm: stats(y.map((v) => v.frictionBoundCm)), pairs: can.filter(Boolean).length, fails: can.filter((c, i) => c && alike(i)).length };
        })(),
      };
    };

    const delayPair = await pair({ delay: 0.1 }, { delay: 0.3 });
    const frictionPair = await pair({ friction: RULES.lowFriction }, { friction: 1.0 });
    const skates = contact.map((a) => a.footSkateCm);
    return {
      grid: 'kick, punch, spinkick x facings 0..315 step 45 x {standing: humanoid3d_walk held, walking: humanoid3d_walk playing} x strength {1, 2}',
      responses: all.length,
      misses: all.length - contact.length,
      missed: all.filter((a) => !a.contact).map((a) => `${short(a.scenario.attackerClip)} ${a.scenario.facingDeg} ${a.scenario.recipientHold ? 'standing' : 'walking'} strength ${a.scenario.strength}`),
      counterfactualMismatches: {
        rule: 'the frames before the impact are the no-hit counterfactual rebuilt from result.scenario (root raised out of the ground at most); the push away of the others compares unlike motions',
        count: all.filter((a) => !beforeMatches(a)).length,
      },
      transitionTime: stats(contact.map((a) => a.transitionTime)),
      activeTime: stats(contact.map((a) => a.activeTime)),
      rules: {
        pushAway: {
          rule: `root and centre of mass farther from the attacker than without the hit ${RULES.pushTime} s after impact (m; a miss fails)`,
          rootM: stats(contact.map((a) => a.pushAwayRoot)),
          comM: stats(contact.map((a) => a.pushAwayCom)),
          ...perResponse('pushAway'),
        },
        jointSpeed: {
          rule: `no joint faster than ${RULES.maxJointSpeed} rad/s inside the transition unless the found clip is (rad/s)`,
          ...stats(contact.map((a) => a.peakJointSpeed)),
          foundClipPeak: stats(contact.map((a) => a.clipPeakJointSpeed)),
          ...perResponse('jointSpeed'),
        },
        rootSpeed: {
          rule: `no root faster than ${RULES.maxRootSpeed} m/s inside the transition unless the found clip is (m/s)`,
          ...stats(contact.map((a) => a.peakRootSpeed)),
          foundClipPeak: stats(contact.map((a) => a.clipPeakRootSpeed)),
          ...perResponse('rootSpeed'),
        },
        groundPenetration: {
          rule: `no body of either character more than ${RULES.maxGroundPenetrationCm} cm below the ground, whole result (cm)`,
          ...stats(all.map((a) => a.groundPenetrationCm)),
          deepestIsTheAttacker: all.filter((a) => a.groundPenetrationWho === 'attacker').length,
          ...perResponse('groundPenetration'),
        },
        characterPenetration: {
          rule: `the characters' capsule proxies overlap by at most ${RULES.maxCharacterPenetrationCm} cm, whole result (cm)`,
          ...stats(all.map((a) => a.characterPenetrationCm)),
          ...perResponse('characterPenetration'),
        },
        footSlip: {
          rule: "no rule: the largest planted-foot slide in the transition as a viewer sees it, the physics' slip on the ground included (cm)",
          ...stats(contact.map((a) => a.footSlipCm)),
        },
        footSkate: {
          rule: `median planted-foot slide in the transition, unless it is simulation 2's own slip of that foot, at most ${RULES.maxFootSkateMedianCm} cm over the grid (cm; fails: responses above it)`,
          ...stats(skates),
          medianHolds: median(skates) <= RULES.maxFootSkateMedianCm,
          ...failCount(contact, (a) => a.footSkateCm > RULES.maxFootSkateMedianCm),
        },
        departure: {
          rule: `the output's centre of mass stays within ${RULES.maxDepartureCm} cm of simulation 2's over the transition (cm; larger is a slide the physics never made)`,
          ...stats(contact.map((a) => a.departureCm)),
          ...failCount(contact, (a) => a.departureCm > RULES.maxDepartureCm),
        },
        floating: {
          rule: `where simulation 2's body touches the ground, the output's lowest point is at most ${RULES.maxFloatCm} cm above it over the transition (cm; a body held up by nothing)`,
          ...stats(contact.map((a) => a.floatCm)),
          ...failCount(contact, (a) => a.floatCm > RULES.maxFloatCm),
        },
        attackerShift: {
          rule: "no rule: how far the attacker's root comes from where its own clip puts it after the impact (its simulation, and the push back out of the recipient), cm",
          ...stats(contact.map((a) => a.attackerShiftCm)),
        },
        attackerFootSkate: {
          rule: "no rule: the largest slide of a planted attacker foot after the impact beyond its own clip's, cm (what stopping the attacker costs its feet)",
          ...stats(contact.map((a) => a.attackerFootSkateCm)),
          over5Cm: contact.filter((a) => a.attackerFootSkateCm > 5).length,
        },
        strength: {
          rule: 'strength 2 gives a faster centre-of-mass speed away (first 0.25 s) and a larger push away than strength 1 (a miss fails)',
          pairs: soft.length,
          comSpeedAwayStrength1: stats(soft.map((a) => a.pushSpeedCom)),
          comSpeedAwayStrength2: stats(hard.map((a) => a.pushSpeedCom)),
          pushAwayComStrength1: stats(soft.map((a) => a.pushAwayCom)),
          pushAwayComStrength2: stats(hard.map((a) => a.pushAwayCom)),
          ...failCount(soft, (a, i) => strengthFailure(a, hard[i]!) !== null),
        },
        delay: (() => {
          const { physicallyPossible: _, ...rest } = delayPair;
          return { rule: `delay 0.1 vs 0.3 s: centre of mass ${RULES.pushTime} s after impact, foot slip or a body's place within that time differ by more than ${RULES.minVariantDifferenceCm} cm`, ...rest };
        })(),
        friction: {
          rule: `friction ${RULES.lowFriction} vs 1.0: centre of mass ${RULES.pushTime} s after impact, foot slip or a body's place within that time differ by more than ${RULES.minVariantDifferenceCm} cm; physicallyPossible: the pairs where Coulomb's law lets friction ${RULES.lowFriction} move the centre of mass more than that over the transition (FrameAudit.frictionBoundCm of the 1.0 variant), and the fails among them`,
          ...frictionPair,
        },
      },
      wallSeconds: round((performance.now() - t0) / 1000),
    };
  } finally {
    physics.free();
  }
}
