/**
 * Issue 10's rules on the 24-strike grid (kick, punch and spin kick at the 8 facings on a standing
 * recipient, humanoid3d_walk held), checked from the frames alone by the frame audit
 * (./frame-audit.ts): never from result.quality, the figures the pipeline reports about itself.
 *
 * Rules that do not hold yet run only with BURST_STRICT_QUALITY=1 (the pipeline work of issue 10
 * turns them on one by one); the others always run.
 */
import { afterAll, beforeAll, describe, expect, test } from 'vitest';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import { loadShippedLibrary } from '../../src/core/motion/node-library.ts';
import { LocalPhysics, LocalSearch } from '../../src/core/response/local.ts';
import type { ResponseContext } from '../../src/core/response/pipeline.ts';
import type { Scenario } from '../../src/core/response/types.ts';
import { assertBeforeMatches, auditGrid, describeScenario, median, ruleFailures, RULES, strengthFailure, strikeGrid, variantDifferenceCm, variantsAlike, type FrameAudit } from './frame-audit.ts';
import { physics } from './load.ts';

const strict = process.env.BURST_STRICT_QUALITY === '1';
const SLOW = 180_000;

let local: LocalPhysics;
let ctx: ResponseContext;
let grid: FrameAudit[];

const STANDING = { recipientHold: true } as const;

beforeAll(async () => {
  const library = await loadShippedLibrary();
  local = new LocalPhysics(await physics(), HUMANOID);
  const search = new LocalSearch(library, HUMANOID);
  ctx = { character: HUMANOID, library, physics: local, search, searchWindowFrames: search.database.windowFrames, searchRate: search.database.rate };
  grid = await auditGrid(ctx, strikeGrid(STANDING));
}, SLOW);

afterAll(() => local?.free());

/** The failures of one per-response rule over the grid, each named by its scenario. */
function failing(audits: FrameAudit[], rule: keyof ReturnType<typeof ruleFailures>): string[] {
  return audits.flatMap((a) => {
    const why = ruleFailures(a)[rule];
    return why === null ? [] : [`${describeScenario(a.scenario)}: ${why}`];
  });
}

/** The same grid with each scenario varied by `extra`, audited. */
const variant = (extra: Partial<Scenario>) => auditGrid(ctx, strikeGrid({ ...STANDING, ...extra }));

describe('issue 10 on the 24-strike grid, from the frames', () => {
  test('the frames before the impact are the no-hit counterfactual\'s (raised out of the ground at most), and every strike lands', () => {
    expect(grid).toHaveLength(24);
    for (const a of grid) {
      expect(a.contact, describeScenario(a.scenario)).toBe(true);
      assertBeforeMatches(a);
    }
  });

  test('pushed the right way: root and centre of mass farther from the attacker than without the hit, 0.5 s after impact, at all 8 facings', () => {
    expect(failing(grid, 'pushAway')).toEqual([]);
  });

  test(`no pops: no joint faster than ${RULES.maxJointSpeed} rad/s inside the transition (unless the found clip's own frames are)`, () => {
    expect(failing(grid, 'jointSpeed')).toEqual([]);
  });

  test(`no pops: no root faster than ${RULES.maxRootSpeed} m/s inside the transition (unless the found clip's own frames are)`, () => {
    expect(failing(grid, 'rootSpeed')).toEqual([]);
  });

  test(`out of the ground: no body of either character more than ${RULES.maxGroundPenetrationCm} cm below it, anywhere in the result`, () => {
    expect(failing(grid, 'groundPenetration')).toEqual([]);
  });

  test(`out of the attacker: the two characters interpenetrate by at most ${RULES.maxCharacterPenetrationCm} cm, anywhere in the result`, () => {
    expect(failing(grid, 'characterPenetration')).toEqual([]);
  });

  test(`no slide the physics never made: the output's centre of mass stays within ${RULES.maxDepartureCm} cm of simulation 2's over the transition`, () => {
    const far = grid.filter((a) => !(a.departureCm <= RULES.maxDepartureCm)).map((a) => `${describeScenario(a.scenario)}: ${a.departureCm.toFixed(1)} cm`);
    expect(far).toEqual([]);
  });

  test(`feet that stay planted: the median foot skate over the grid is at most ${RULES.maxFootSkateMedianCm} cm`, () => {
    const skates = grid.map((a) => a.footSkateCm);
    expect(median(skates), `foot skate per response, cm: ${skates.map((v) => v.toFixed(1)).join(' ')}`).toBeLessThanOrEqual(RULES.maxFootSkateMedianCm);
  });

  // A blend that drags a foot across the floor from the impact on, already moving, steps it
  // (swing.ts draggedAcross): this spin kick's blend slid the standing walker's feet 40 and 55 cm
  // into the found spin's wide stance, 36.5 cm of skate, before it did.
  test(`feet that stay planted where the blend drags them from the first frame: the spin kick at 270 degrees, strength 2, skates at most ${RULES.maxFootSkateMedianCm} cm`, async () => {
    const [a] = await auditGrid(ctx, [{ attackerClip: 'humanoid3d_spinkick', recipientClip: 'humanoid3d_walk', facingDeg: 270, strength: 2, ...STANDING }]);
    expect(a!.contact).toBe(true);
    expect(a!.footSkateCm).toBeLessThanOrEqual(RULES.maxFootSkateMedianCm);
  });

  // Where simulation 2 stands on the ground the output stands on it too, in every response: the
  // blend's body comes down where it hangs above a floor the physics had weight on (swing.ts
  // settleOnGround), and the lift out of the ground raises no frame on its feet into the air
  // (assemble.ts keepAboveGround).
  test(`no floating, anywhere: where simulation 2's body touches the ground, the output's lowest point is at most ${RULES.maxFloatCm} cm above it, in every response`, () => {
    const floats = grid.map((a) => a.floatCm);
    expect(median(floats), `floating per response, cm: ${floats.map((v) => v.toFixed(1)).join(' ')}`).toBeLessThanOrEqual(1);
    expect(grid.filter((a) => !(a.floatCm <= RULES.maxFloatCm)).map((a) => `${describeScenario(a.scenario)}: ${a.floatCm.toFixed(1)} cm`)).toEqual([]);
  });

  test.skipIf(!strict)('strength is force: strength 2 pushes faster and farther than strength 1, at every facing, for the three strikes', async () => {
    const hard = await variant({ strength: 2 });
    const fails = grid.flatMap((a, i) => {
      const why = strengthFailure(a, hard[i]!);
      return why === null ? [] : [`${describeScenario(a.scenario)}: ${why}`];
    });
    expect(fails).toEqual([]);
  }, SLOW);

  /** Scenarios where two variants look alike: displacement, foot slip and every body's place all within minVariantDifferenceCm (variantsAlike). */
  const alike = (a: FrameAudit[], b: FrameAudit[]) =>
    a.flatMap((x, i) => {
      const d = variantDifferenceCm(x, b[i]!);
      return !variantsAlike(d)
        ? []
        : [`${describeScenario(x.scenario)}: displacement ${d.displacement.toFixed(1)} cm, foot slip ${d.footSlip.toFixed(1)} cm, bodies ${d.body.toFixed(1)} cm apart`];
    });

  test.skipIf(!strict)(`the delay matters: 0.1 s and 0.3 s differ by more than ${RULES.minVariantDifferenceCm} cm in displacement, foot slip or a body's place`, async () => {
    expect(alike(await variant({ delay: 0.1 }), await variant({ delay: 0.3 }))).toEqual([]);
  }, SLOW);

  // Where friction 1.0's simulation 2 never asks the ground for more than friction 0.2 could give
  // (its Coulomb bound, FrameAudit.frictionBoundCm, within the rule's 5 cm), no floor of 0.2 can
  // move the body 5 cm: the rule holds only where the physics lets it (9 of the 48 on this grid).
  test.skipIf(!strict)(`the friction matters where Coulomb's law lets it: ${RULES.lowFriction} and 1.0 differ by more than ${RULES.minVariantDifferenceCm} cm in displacement, foot slip or a body's place`, async () => {
    const low = await variant({ friction: RULES.lowFriction }), high = await variant({ friction: 1.0 });
    const possible = high.map((a) => a.frictionBoundCm > RULES.minVariantDifferenceCm);
    expect(possible.some(Boolean)).toBe(true);
    expect(alike(low.filter((_a, i) => possible[i]), high.filter((_a, i) => possible[i]))).toEqual([]);
  }, SLOW);
});
