/**
 * A game's hits (respondToImpulse) audited from their frames (bench/impulse-audit.ts, the audit
 * the bench's impulses section runs over its 96 hits): a walker and a runner struck on the chest
 * from four directions with 40, 90 and 150 N s, and the runner lightly from all eight. Captured
 * clips dip into the floor in places, a body thrown faster than the blend's root limit moves as
 * fast as the physics throws it, and a runner struck from the side runs on: no body in the ground,
 * no root jump, and the body carried along the impulse beyond the no-hit motion.
 */
import { beforeAll, describe, expect, test } from 'vitest';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import { loadShippedLibrary } from '../../src/core/motion/node-library.ts';
import { LocalPhysics, LocalSearch } from '../../src/core/response/local.ts';
import type { ResponseContext } from '../../src/core/response/pipeline.ts';
import { ROOT_CORRECTION_SPEED } from '../../src/core/response/burst.ts';
import { auditImpulseGrid, describeHit, impulseGrid, type ImpulseAudit } from '../../bench/impulse-audit.ts';
import { RULES } from './frame-audit.ts';
import { physics } from './load.ts';

const SLOW = 180_000;
let audits: ImpulseAudit[];

beforeAll(async () => {
  const library = await loadShippedLibrary();
  const p = new LocalPhysics(await physics(), HUMANOID);
  const search = new LocalSearch(library, HUMANOID);
  const ctx: ResponseContext = { character: HUMANOID, library, physics: p, search, searchWindowFrames: search.database.windowFrames, searchRate: search.database.rate };
  try {
    // Four directions at the first moment, and every direction of the light hits on the runner.
    audits = await auditImpulseGrid(ctx, impulseGrid().filter((h) => (h.time === 0.3 && h.directionDeg % 90 === 0) || (h.clip === 'humanoid3d_run' && h.impulse === 40)));
  } finally {
    p.free();
  }
}, SLOW);

describe("a game's hits, from the frames", () => {
  test(`out of the ground: no body more than ${RULES.maxGroundPenetrationCm} cm below it, anywhere in the result`, () => {
    expect(audits.length).toBe(36);
    expect(audits.filter((a) => a.groundPenetrationCm > RULES.maxGroundPenetrationCm).map((a) => `${describeHit(a.hit)}: ${a.groundPenetrationCm.toFixed(1)} cm`)).toEqual([]);
  });

  test(`pushed the right way: the centre of mass farther along the impulse than without the hit, ${RULES.pushTime} s after it`, () => {
    expect(audits.filter((a) => !(a.pushAlong > 0)).map((a) => `${describeHit(a.hit)}: ${a.pushAlong.toFixed(2)} m (${a.clip})`)).toEqual([]);
  });

  test('no root jump: inside the transition the root moves no faster than 5 m/s, or than simulation 2 or the found clip moves their own plus the blend\'s correction', () => {
    const jumps = audits.filter((a) => a.peakRootSpeed > Math.max(RULES.maxRootSpeed, a.ownRootSpeed + ROOT_CORRECTION_SPEED) + 0.1);
    expect(jumps.map((a) => `${describeHit(a.hit)}: ${a.peakRootSpeed.toFixed(1)} m/s (own ${a.ownRootSpeed.toFixed(1)})`)).toEqual([]);
  });
});
