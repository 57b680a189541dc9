/**
 * The hand-over joins the body simulation 2 left, not one the search imagined: a kick that knocks
 * a walker onto its back (the page's knockdown preset) must not be blended into a clip lying the
 * other way up, which turns the whole body over through upright (it stood up and dived forward
 * into the crawl, its pelvis turned 3.0 rad at the hand-over and stood 0.7 m above simulation 2's
 * while simulation 2 lay on the floor). Measured from the frames: the result's recipient against
 * simulation 2's own poses.
 */
import { afterAll, beforeAll, expect, test } from 'vitest';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import { POSE_ROOT_ROT, POSE_STRIDE } from '../../src/core/character/layout.ts';
import { loadShippedLibrary } from '../../src/core/motion/node-library.ts';
import { quatAngleBetween } from '../../src/core/motion/quat.ts';
import { LocalPhysics, LocalSearch } from '../../src/core/response/local.ts';
import { computeResponse, type ResponseContext } from '../../src/core/response/pipeline.ts';
import type { ResponseResult } from '../../src/core/response/types.ts';
import { FELL_PELVIS_HEIGHT } from '../../src/core/response/types.ts';
import { physics } from './load.ts';

let local: LocalPhysics;
let r: ResponseResult;

beforeAll(async () => {
  const library = await loadShippedLibrary();
  local = new LocalPhysics(await physics(), HUMANOID);
  const search = new LocalSearch(library, HUMANOID);
  const ctx: ResponseContext = { character: HUMANOID, library, physics: local, search, searchWindowFrames: search.database.windowFrames, searchRate: search.database.rate };
  // the knockdown preset (src/app/presets.ts)
  r = await computeResponse(ctx, { attackerClip: 'humanoid3d_kick', recipientClip: 'humanoid3d_walk', recipientHold: true, facingDeg: 45, strength: 2.5 }, undefined, { simulations: true });
});

afterAll(() => local?.free());

test('a knockdown onto the back is not turned over through upright to join its clip', () => {
  const sim2 = r.simulations!.sim2;
  const last = sim2.frameCount - 1;
  const out = r.recipient.poses;
  // simulation 2 really lies on the floor at its end
  expect(sim2.poses[last * POSE_STRIDE + 1]).toBeLessThan(FELL_PELVIS_HEIGHT);
  // the blend's turn of the pelvis at the hand-over (the result's frame where simulation 2 ends)
  const turn = quatAngleBetween(sim2.poses, last * POSE_STRIDE + POSE_ROOT_ROT, out, (sim2.fromFrame + last) * POSE_STRIDE + POSE_ROOT_ROT);
  expect(turn).toBeLessThan(1.5);
  // and the pelvis goes down with simulation 2's, never standing far above it on the way
  let above = -Infinity;
  for (let k = 0; k <= last; k++) above = Math.max(above, out[(sim2.fromFrame + k) * POSE_STRIDE + 1]! - sim2.poses[k * POSE_STRIDE + 1]!);
  expect(above).toBeLessThan(0.2);
});
