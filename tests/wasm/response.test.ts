/**
 * The dynamic response end to end (paper sections 4 and 5) on the real physics module and the
 * shipped library: a standing recipient (humanoid3d_walk held at its double-support first frame)
 * struck by the library's kick.
 */
import { afterAll, beforeAll, describe, expect, test } from 'vitest';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import type { MotionLibrary } from '../../src/core/motion/clip.ts';
import { loadShippedLibrary } from '../../src/core/motion/node-library.ts';
import { LocalPhysics, LocalSearch } from '../../src/core/response/local.ts';
import { headingOf } from '../../src/core/response/placement.ts';
import { computeResponse, type ResponseContext } from '../../src/core/response/pipeline.ts';
import type { ResponseResult, Scenario } from '../../src/core/response/types.ts';
import { physics } from './load.ts';
import { auditResponse } from './frame-audit.ts';
import { BODY_FRAME_STRIDE, BODY_NAMES, POSE_STRIDE, VEL_STRIDE } from '../../src/core/character/layout.ts';
import { computeBodyTransforms } from '../../src/core/motion/fk.ts';
import { makeClip } from '../../src/core/motion/clip-ops.ts';
import { quatAngleBetween } from '../../src/core/motion/quat.ts';
import { samplePose } from '../../src/core/motion/sample.ts';
import { computeImpulseResponse } from '../../src/core/response/impulse.ts';
import { parseBvh } from '../../src/core/motion/bvh-parse.ts';
import { retargetBvh } from '../../src/core/motion/bvh-retarget.ts';
import { writeResultBvh } from '../../src/core/response/export.ts';
import { frameLowestY, poseErrorDeg } from '../../src/core/response/quality.ts';

let library: MotionLibrary;
let local: LocalPhysics;
let ctx: ResponseContext;

const STAND = { recipientClip: 'humanoid3d_walk', recipientHold: true } as const;
const kick = (facingDeg: number, extra: Partial<Scenario> = {}): Scenario => ({ attackerClip: 'humanoid3d_kick', ...STAND, facingDeg, ...extra });

beforeAll(async () => {
  library = await loadShippedLibrary();
  local = new LocalPhysics(await physics(), HUMANOID);
  const search = new LocalSearch(library, HUMANOID);
  ctx = { character: HUMANOID, library, physics: local, search, searchWindowFrames: search.database.windowFrames, searchRate: search.database.rate };
});

afterAll(() => local?.free());

/**
 * From the frames: the worst joint-rotation difference (radians) between the recipient's frames
 * from `at` on (up to the next transition, or the end) and the match's clip at the same times from
 * its match frame. The root is placed in the world, so only the joints are compared.
 */
function landsOnClip(r: ResponseResult, match: { clip: string; clipTime: number }, at: number, lib: MotionLibrary = library): number {
  const clip = lib.clips.find((c) => c.name === match.clip)!;
  const pose = new Float32Array(POSE_STRIDE);
  let worst = 0;
  for (let k = at; k < r.frameCount && (k === at || r.recipient.segment[k] === 2); k++) {
    const t = match.clipTime + (k - at) / r.fps;
    if (t > clip.frameCount / clip.fps) break;
    samplePose(clip, t, pose);
    for (let j = 0; j < 15; j++) worst = Math.max(worst, quatAngleBetween(pose, 7 + 4 * j, r.recipient.poses, k * POSE_STRIDE + 7 + 4 * j));
  }
  return worst;
}

/** The blow's impulse along the horizontal attacker-to-recipient direction at the impact, N s. */
function blowAway(r: ResponseResult): number {
  const a = r.scenario.attackerRootAtImpact, b = r.scenario.recipientRootAtImpact;
  const dx = b[0] - a[0], dz = b[2] - a[2];
  return (r.blow!.impulse[0] * dx + r.blow!.impulse[2] * dz) / Math.hypot(dx, dz);
}

describe('a kick at every facing (the paper\'s Figure 2)', () => {
  const results: ResponseResult[] = [];
  beforeAll(async () => {
    for (let f = 0; f < 360; f += 45) results.push(await computeResponse(ctx, kick(f)));
  });

  test('moves the recipient away from the attacker, at every facing', () => {
    // From the frames, against the no-hit counterfactual (the clips played on without the hit):
    // 0.5 s after the impact the root and the centre of mass a viewer sees are farther from the
    // attacker; and the blow itself pushes away. (Not the centre of mass over the 0.3 s transition
    // alone: the held walking pose kicked in the back, at 180, moves 1 cm away in simulation 2 and
    // then 1.3 cm back toward the kicker, its foot still on the back, and stands 14 cm farther than
    // without the hit 0.5 s after it.)
    for (const r of results) {
      expect(r.contact).toBe(true);
      const a = auditResponse(HUMANOID, library, r);
      expect(a.pushAwayRoot, `facing ${r.scenario.facingDeg}: root`).toBeGreaterThan(0);
      expect(a.pushAwayCom, `facing ${r.scenario.facingDeg}: centre of mass`).toBeGreaterThan(0);
      expect(blowAway(r), `facing ${r.scenario.facingDeg}: blow`).toBeGreaterThan(5);
    }
  });

  test('gives reactions that differ with the facing', () => {
    const shifts = results.map((r) => r.quality!.comShift);
    for (let i = 0; i < shifts.length; i++) {
      for (let j = i + 1; j < shifts.length; j++) {
        const d = Math.hypot(shifts[i]![0] - shifts[j]![0], shifts[i]![1] - shifts[j]![1], shifts[i]![2] - shifts[j]![2]);
        expect(d, `facings ${i * 45} and ${j * 45}`).toBeGreaterThan(1e-3);
      }
    }
  });

  test('lands exactly on the found clip, with no NaN and no body of either character more than 2 cm below the ground', () => {
    for (const r of results) {
      expect(landsOnClip(r, r.match!, Math.round((r.impactTime + r.match!.handoverTime) * r.fps)), `facing ${r.scenario.facingDeg}`).toBeLessThan(1e-3);
      expect(r.recipient.poses.every(Number.isFinite)).toBe(true);
      expect(r.attacker.poses.every(Number.isFinite)).toBe(true);
      const b = new Float32Array(BODY_FRAME_STRIDE);
      for (const poses of [r.recipient.poses, r.attacker.poses]) {
        for (let k = 0; k < r.frameCount; k++) {
          computeBodyTransforms(HUMANOID, poses.subarray(k * POSE_STRIDE, (k + 1) * POSE_STRIDE), 1, b);
          expect(frameLowestY(HUMANOID, b, 0), `facing ${r.scenario.facingDeg} frame ${k}`).toBeGreaterThan(-0.02);
        }
      }
      // The frames are labelled before, transition, after, in that order (a later hit adds a
      // transition of its own after the first).
      const seg = Array.from(r.recipient.segment);
      const first = seg.indexOf(1);
      expect(first).toBe(Math.round(r.impactTime * r.fps));
      expect(seg.slice(0, first).every((s) => s === 0)).toBe(true);
      expect(seg.slice(first, first + Math.round(r.match!.handoverTime * r.fps) + 1).every((s) => s === 1)).toBe(true);
      if (r.laterHits.length === 0) expect(seg).toEqual([...seg].sort());
    }
  });
});

test('a harder strike (a larger impulse on the chest) moves the recipient farther, in its direction', async () => {
  const walk = library.clips.find((c) => c.name === 'humanoid3d_walk')!;
  const pose = walk.poses.slice(0, POSE_STRIDE);
  const hit = (n: number) =>
    computeImpulseResponse(ctx, {
      pose, velocity: new Float32Array(VEL_STRIDE), recipientClip: 'humanoid3d_walk', recipientTime: 0,
      body: 2, point: [pose[0]!, 1.3, pose[2]!], impulse: [n, 0, 0],
    });
  // Measured from the frames: the root's x a second after the impact, against its x at the impact.
  const shifts = [];
  for (const n of [-60, -20, 20, 60]) {
    const r = await hit(n);
    const k0 = Math.round(r.impactTime * r.fps), k1 = Math.min(r.frameCount - 1, k0 + r.fps);
    shifts.push(r.recipient.poses[k1 * POSE_STRIDE]! - r.recipient.poses[k0 * POSE_STRIDE]!);
  }
  // Along the impulse: negative for the pushes toward -x, positive toward +x, and larger for harder ones.
  expect(shifts[0]).toBeLessThan(shifts[1]!);
  expect(shifts[1]).toBeLessThan(0);
  expect(shifts[2]).toBeGreaterThan(0);
  expect(shifts[3]).toBeGreaterThan(shifts[2]!);
});

describe('the reaction delay', () => {
  test('the controller turns toward the found clip only after the delay: delays of 0.1 and 0.3 s act alike until 0.1 s, then differ', async () => {
    // Until its delay, simulation 2 tracks the previous motion whatever the found clip, so two
    // responses that differ only in the delay run the same physics up to the shorter delay.
    const torque = (r: ResponseResult) => r.trajectories!.sim2TorqueNorm;
    const short = await computeResponse(ctx, kick(0, { delay: 0.1 }));
    const long = await computeResponse(ctx, kick(0, { delay: 0.3 }));
    const k = Math.floor(0.1 * short.fps);
    for (let i = 0; i <= k; i++) expect(torque(short)[i], `frame ${i}`).toBe(torque(long)[i]);
    // The body is alive from the impact on: the controller acts during the delay too.
    expect(torque(long).slice(1, k).every((v) => v > 0)).toBe(true);
    let differ = 0;
    for (let i = k + 1; i < Math.min(torque(short).length, torque(long).length); i++) differ = Math.max(differ, Math.abs(torque(short)[i]! - torque(long)[i]!));
    expect(differ).toBeGreaterThan(1);
  });
});

describe('bad scenarios', () => {
  test('an unknown clip names it', async () => {
    await expect(computeResponse(ctx, kick(0, { attackerClip: 'humanoid3d_headbutt' }))).rejects.toThrow(/attackerClip: unknown clip "humanoid3d_headbutt"/);
  });
  test('a facing that is not a number names the field', async () => {
    await expect(computeResponse(ctx, kick(NaN))).rejects.toThrow(/facingDeg: expected a number .* got NaN/);
  });
  test('a delay outside 0 to 0.5 s is refused', async () => {
    await expect(computeResponse(ctx, kick(0, { delay: 0.8 }))).rejects.toThrow(/delay: expected a number from 0 to 0.5 s, got 0.8/);
  });
  test('a distance at which nothing touches plays the clips through', async () => {
    const r = await computeResponse(ctx, kick(0, { distance: 6 }));
    expect(r.contact).toBe(false);
    expect(r.match).toBeNull();
    expect(Array.from(r.recipient.segment).every((s) => s === 0)).toBe(true);
    expect(r.frameCount).toBeGreaterThan(10);
  });
});

test('the same scenario twice gives bit-identical frames', async () => {
  const a = await computeResponse(ctx, kick(90));
  const b = await computeResponse(ctx, kick(90));
  expect(Buffer.from(a.recipient.poses.buffer).equals(Buffer.from(b.recipient.poses.buffer))).toBe(true);
  expect(Buffer.from(a.attacker.poses.buffer).equals(Buffer.from(b.attacker.poses.buffer))).toBe(true);
  expect(a.match).toEqual(b.match);
});

test('the BVH export holds both characters, every frame, and reads back as the same motion', async () => {
  const r = await computeResponse(ctx, kick(45));
  const bvh = parseBvh(writeResultBvh(r, HUMANOID), 'result.bvh');
  expect(bvh.frameCount).toBe(r.frameCount);
  expect(bvh.joints.filter((j) => j.name.startsWith('attacker_')).length).toBe(16);
  for (const who of ['recipient', 'attacker'] as const) {
    const map = Object.fromEntries(BODY_NAMES.map((b) => [b, `${who}_${b}`]));
    const clip = retargetBvh(bvh, { map, units: 'cm', name: who, ground: 'as-is' });
    const poses = r[who].poses;
    let worst = 0, rootErr = 0;
    for (let f = 0; f < r.frameCount; f++) {
      worst = Math.max(worst, poseErrorDeg(clip.poses, f * POSE_STRIDE, poses, f * POSE_STRIDE));
      for (let a = 0; a < 3; a++) rootErr = Math.max(rootErr, Math.abs(clip.poses[f * POSE_STRIDE + a]! - poses[f * POSE_STRIDE + a]!));
    }
    expect(worst, who).toBeLessThan(0.01);
    expect(rootErr, who).toBeLessThan(1e-4);
  }
});

describe('a second hit after the first burst (a one-two; the paper handled only one)', () => {
  // One-twos built from the shipped punch: the punch up to its full reach, then the punch again
  // from its wind-up, continuing from where the first left the attacker and stepping in 10, 20 or
  // 30 cm over 0.3 s. Against a recipient that walks (or stands) at each facing, some meet the
  // second punch too.
  let withCtx: ResponseContext;
  const scenarios: Scenario[] = [];
  beforeAll(() => {
    const punch = library.clips.find((c) => c.name === 'humanoid3d_punch')!;
    const f1 = Math.round(0.95 * punch.fps), f0 = Math.round(0.5 * punch.fps);
    const dx = punch.poses[f1 * POSE_STRIDE]! - punch.poses[f0 * POSE_STRIDE]!;
    const dz = punch.poses[f1 * POSE_STRIDE + 2]! - punch.poses[f0 * POSE_STRIDE + 2]!;
    const h = headingOf(punch.poses, f1 * POSE_STRIDE + 3);
    const clips = [0.1, 0.2, 0.3].map((stepIn) => {
      const first = punch.poses.slice(0, f1 * POSE_STRIDE), again = punch.poses.slice(f0 * POSE_STRIDE);
      for (let i = 0; i < again.length; i += POSE_STRIDE) {
        const step = stepIn * Math.min(1, i / POSE_STRIDE / (0.3 * punch.fps));
        again[i]! += dx + step * Math.sin(h);
        again[i + 2]! += dz + step * Math.cos(h);
      }
      const poses = new Float32Array(first.length + again.length);
      poses.set(first);
      poses.set(again, first.length);
      return makeClip(`one-two ${stepIn}`, punch.fps, poses);
    });
    const lib = { clips: [...library.clips, ...clips] };
    withCtx = { ...ctx, library: lib, search: new LocalSearch(lib, HUMANOID) };
    for (const c of clips) for (const recipientHold of [true, false]) for (let f = 0; f < 360; f += 45) {
      scenarios.push({ attackerClip: c.name, recipientClip: 'humanoid3d_walk', recipientHold, facingDeg: f });
    }
  });

  test('starts a new burst from the current state, which lands exactly on its own found clip', { timeout: 60_000 }, async () => {
    let seen = 0;
    for (const sc of scenarios) {
      const r = await computeResponse(withCtx, sc);
      if (r.laterHits.length === 0) continue;
      seen++;
      const h = r.laterHits[0]!;
      const where = `${sc.attackerClip} at facing ${sc.facingDeg}${sc.recipientHold ? ' standing' : ' walking'}`;
      expect(h.impactTime, where).toBeGreaterThan(r.impactTime);
      expect(landsOnClip(r, h.match, Math.round(h.transition.end * r.fps), withCtx.library), where).toBeLessThan(1e-3);
      // The new burst starts from the state the first one had reached: no seam at its start, no more
      // than the motion of one frame, and no pop inside it.
      expect(h.quality.spliceIn.poseDeg, where).toBeLessThan(20);
      expect(h.quality.peakJointSpeed, where).toBeLessThan(40);
      // The later burst's transition runs from its impact to its hand-over, then its found clip plays.
      const seg = Array.from(r.recipient.segment);
      const k0 = Math.round(h.transition.start * r.fps), k1 = Math.round(h.transition.end * r.fps);
      expect(seg.slice(k0, k1 + 1).every((v) => v === 1), where).toBe(true);
      if (k1 + 1 < seg.length) expect(seg[k1 + 1], where).toBe(2);
      expect(seg[Math.round(r.impactTime * r.fps)], where).toBe(1);
      expect(r.recipient.poses.every(Number.isFinite), where).toBe(true);
      // With maxBursts 1 (the paper), the first found clip simply plays on.
      const one = await computeResponse({ ...withCtx, options: { maxBursts: 1 } }, sc);
      expect(one.laterHits).toEqual([]);
    }
    expect(seen).toBeGreaterThanOrEqual(1);
  });
});

test('every strike against a walking and a running recipient, at every facing, gives finite frames that land on their clips', async () => {
  let diverged = 0;
  for (const attackerClip of ['humanoid3d_kick', 'humanoid3d_punch', 'humanoid3d_spinkick']) {
    for (const recipientClip of ['humanoid3d_walk', 'humanoid3d_run']) {
      for (let facingDeg = 0; facingDeg < 360; facingDeg += 45) {
        const r = await computeResponse(ctx, { attackerClip, recipientClip, facingDeg });
        const where = `${attackerClip} on ${recipientClip} at ${facingDeg} deg`;
        expect(r.recipient.poses.every(Number.isFinite), where).toBe(true);
        expect(r.attacker.poses.every(Number.isFinite), where).toBe(true);
        // Each burst lands on its clip, unless the next hit comes before its hand-over (the spin kick
        // on a runner at 180 degrees: the next burst starts 0.4 s before, from where the first is).
        const bursts = r.contact ? [{ match: r.match!, transition: r.transition! }, ...r.laterHits] : [];
        bursts.forEach((b, i) => {
          const next = r.laterHits[i];
          if (next && next.impactTime < b.transition.end) return;
          expect(landsOnClip(r, b.match, Math.round(b.transition.end * r.fps)), where).toBeLessThan(1e-3);
        });
        if (r.warnings.some((w) => w.includes('diverged'))) diverged++;
      }
    }
  }
  // A pass that diverges is reported and held at its last good frame; it must stay the exception.
  expect(diverged).toBeLessThanOrEqual(3);
});

describe('strength is force', () => {
  // Strength scales the striking limb's mass with the clip played as captured: the same strike
  // lands at the same moment, and the blow the physics delivers carries more momentum. A kick's
  // blow grows at every facing. A punch's too, except where the straight arm meets the body side
  // on (45 and 225 degrees here): there it presses with the whole attacker, which follows its clip
  // under a stiff root servo, and a heavier arm adds next to nothing (37 against 38 N s measured).
  const strikes: [string, number][] = [['humanoid3d_kick', 0], ['humanoid3d_spinkick', 0], ['humanoid3d_punch', 2]];
  test.each(strikes)('%s: strength 2 delivers a larger blow than strength 1 at every facing (but %i), with the strike at the same moment', async (attackerClip, allowed) => {
    const flat: string[] = [];
    for (let f = 0; f < 360; f += 45) {
      const soft = await computeResponse(ctx, { attackerClip, ...STAND, facingDeg: f, strength: 1 });
      const hard = await computeResponse(ctx, { attackerClip, ...STAND, facingDeg: f, strength: 2 });
      const where = `${attackerClip} at ${f}`;
      expect(hard.impactTime, where).toBe(soft.impactTime);
      // The attacker's frames up to the impact are the same clip at the same speed.
      const n = Math.round(soft.impactTime * soft.fps) * POSE_STRIDE;
      expect(Array.from(hard.attacker.poses.subarray(0, n)), where).toEqual(Array.from(soft.attacker.poses.subarray(0, n)));
      const mag = (r: ResponseResult) => Math.hypot(...r.blow!.impulse);
      expect(mag(soft), where).toBeGreaterThan(5);
      if (!(mag(hard) > mag(soft))) flat.push(`${where}: ${mag(soft).toFixed(1)} -> ${mag(hard).toFixed(1)} N s`);
    }
    expect(flat.length, flat.join('; ')).toBeLessThanOrEqual(allowed);
  });
});

describe('feet that step in turn stand on the floor', () => {
  // Its trailing foot cannot stay behind a body that goes on forward: held there while the front
  // foot stepped, the leg fell 7 cm short, lifted it, and the body hung with both feet off a floor
  // simulation 2 stood on (5.6 and 5.8 cm at strength 1 and 2). The trailing foot steps first.
  test.each([1, 2])('a walker kicked mid-stride from the side at strength %i stands on a foot wherever simulation 2 stands (within 3 cm)', async (strength) => {
    const r = await computeResponse(ctx, { attackerClip: 'humanoid3d_kick', recipientClip: 'humanoid3d_walk', recipientHold: false, facingDeg: 90, strength }, undefined, { simulations: true });
    expect(auditResponse(HUMANOID, library, r).floatCm).toBeLessThanOrEqual(3);
  });

  // A punch from the front-left blended into the cartwheel's wide stance: the foot that stepped
  // first, held where it landed while the other stepped, was out of its leg's reach, hung 4-6 cm up,
  // and the body with both feet in the air 5 cm above the floor. The order whose held feet the legs
  // reach steps the other foot first.
  test('a standing walker punched at 315 stands on a foot wherever simulation 2 stands (within 3 cm)', async () => {
    const r = await computeResponse(ctx, { attackerClip: 'humanoid3d_punch', ...STAND, facingDeg: 315, strength: 1 }, undefined, { simulations: true });
    expect(auditResponse(HUMANOID, library, r).floatCm).toBeLessThanOrEqual(3);
  });
});
