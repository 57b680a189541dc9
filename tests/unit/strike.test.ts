/**
 * Strikes that land: the striking body found from the motion, a scene placed so that it reaches
 * the trunk or head first, and a contact check that cannot step over a fast limb.
 */
import { beforeAll, describe, expect, test } from 'vitest';
import { BODY_COUNT, BODY_FRAME_STRIDE, BODY_NAMES, MIRROR_BODY, POSE_STRIDE } from '../../src/core/character/layout.ts';
import { computeBodyTransforms } from '../../src/core/motion/fk.ts';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import type { MotionLibrary } from '../../src/core/motion/clip.ts';
import { loadShippedLibrary } from '../../src/core/motion/node-library.ts';
import { sweptFirstContact, type BodySource } from '../../src/core/response/contact.ts';
import { capsuleProxies, deepestOverlap, segmentDistanceSq, worldSegments } from '../../src/core/response/proxies.ts';
import { COVER_GAP, isStrikeContact, placeSceneApart, trackPose } from '../../src/core/response/scene.ts';
import { findStrike, strikeDepthAt, strikeDistance, TARGET_MASK } from '../../src/core/response/strike.ts';
import { rng } from './search.fixture.ts';

let library: MotionLibrary;
beforeAll(async () => {
  library = await loadShippedLibrary();
});
const clip = (name: string) => library.clips.find((c) => c.name === name)!;

test('the striking body is found from the motion: the kicks strike with a foot, the punch with a hand', () => {
  expect(BODY_NAMES[findStrike(clip('humanoid3d_kick'), 0).body]).toMatch(/Foot$/);
  expect(BODY_NAMES[findStrike(clip('humanoid3d_spinkick'), 0).body]).toMatch(/Foot$/);
  expect(BODY_NAMES[findStrike(clip('humanoid3d_punch'), 0).body]).toMatch(/Hand$/);
  // Its mirror strikes with the other side.
  const k = findStrike(clip('humanoid3d_kick'), 0).body, m = findStrike(clip('humanoid3d_kick (mirrored)'), 0).body;
  expect(m).toBe(MIRROR_BODY[k]);
  expect(m).not.toBe(k);
});

describe('the scene is placed so that the strike lands first', () => {
  const strikes = ['humanoid3d_kick', 'humanoid3d_punch', 'humanoid3d_spinkick'];
  test.each(strikes)('%s: at every facing the first contact is the strike, or the scene says what touched first', (name) => {
    let clean = 0;
    for (let f = 0; f < 360; f += 45) {
      const p = placeSceneApart(HUMANOID, clip(name), clip('humanoid3d_walk'), {
        facing: (f * Math.PI) / 180, attackerStart: 0, recipientStart: 0, recipientHold: true,
      });
      expect(p.contact, `${name} at ${f}`).not.toBeNull();
      const strike = isStrikeContact(p.scene, p.contact!);
      if (!strike) expect(p.warnings.join(' '), `${name} at ${f}`).toMatch(/first contact is the attacker's \w+ on the recipient's \w+/);
      else if (!p.warnings.some((w) => w.includes('grazes'))) clean++;
      // Where the strike lands, it reaches into the trunk or head.
      if (strike) expect(p.scene.strikeDepth, `${name} at ${f}`).toBeGreaterThan(0.015);
    }
    // The straight kick and the punch land cleanly from every side.
    if (name !== 'humanoid3d_spinkick') expect(clean).toBe(8);
  });

  test('a strike that meets a hand or forearm before the trunk or head says so; an arm lying on the trunk does not', () => {
    const proxies = capsuleProxies(HUMANOID);
    const pose = new Float32Array(POSE_STRIDE), bodies = new Float32Array(BODY_FRAME_STRIDE), seg = new Float64Array(6 * BODY_COUNT);
    let said = 0, lying = 0;
    for (const name of strikes) {
      for (let f = 0; f < 360; f += 45) {
        const p = placeSceneApart(HUMANOID, clip(name), clip('humanoid3d_walk'), { facing: (f * Math.PI) / 180, attackerStart: 0, recipientStart: 0, recipientHold: true });
        const c = p.contact!;
        const says = p.warnings.some((w) => w.startsWith(`the strike meets the recipient's ${BODY_NAMES[c.recipientBody]} first`));
        if (!isStrikeContact(p.scene, c) || ((TARGET_MASK >> c.recipientBody) & 1) === 1) {
          expect(says, `${name} at ${f}`).toBe(false);
          continue;
        }
        // The struck body's capsule surface against the trunk's and head's, at the contact.
        trackPose(p.scene.recipient, c.time, pose);
        computeBodyTransforms(HUMANOID, pose, 1, bodies);
        worldSegments(proxies, bodies, 0, seg);
        let gap = Infinity;
        for (let j = 0; j < BODY_COUNT; j++) {
          if (((TARGET_MASK >> j) & 1) === 1) gap = Math.min(gap, Math.sqrt(segmentDistanceSq(seg, 6 * c.recipientBody, seg, 6 * j)) - proxies[7 * c.recipientBody + 6]! - proxies[7 * j + 6]!);
        }
        expect(says, `${name} at ${f}: ${BODY_NAMES[c.recipientBody]} ${(gap * 100).toFixed(1)} cm from the trunk or head`).toBe(gap > COVER_GAP);
        if (says) said++;
        else lying++;
      }
    }
    // The kick at 0 meets the walker's swinging hand, 25 cm before its belly; upper arms lie on the trunk's side.
    expect(said).toBeGreaterThan(0);
    expect(lying).toBeGreaterThan(0);
  });
});

describe('the swept contact check', () => {
  // Character A stands 3 m off but for its right hand, which sweeps across B's trunk at 30 m/s,
  // crossing it between two 30 fps checks. A check of the 30 fps frames alone sees no contact.
  const proxies = capsuleProxies(HUMANOID);
  const rest = new Float64Array(BODY_FRAME_STRIDE);
  for (let b = 0; b < 16; b++) rest[b * 7 + 6] = 1;
  const make = (x: number, z: number, moving: number | null, speed: number): BodySource => (t, out) => {
    out.set(rest);
    for (let b = 0; b < 16; b++) {
      out[b * 7] = b === moving ? -1.5 + speed * t : x;
      out[b * 7 + 1] = b === moving ? 1.3 : 1.0 + 0.02 * b;
      out[b * 7 + 2] = z;
    }
  };
  const a = make(-3, 0, 6, 30);
  const b = make(0, 0.05, null, 0);

  test('a limb that passes through the other body between two checks is caught, and the rewind time lies before it', () => {
    const c = sweptFirstContact(HUMANOID, a, b, 0, 0.2);
    expect(c).not.toBeNull();
    expect(c!.attackerBody).toBe(6);
    expect(c!.freeTime).toBeLessThan(c!.time);
    // The contact really starts between the free sample and the contact sample.
    const segA = new Float64Array(96), segB = new Float64Array(96), bodies = new Float64Array(BODY_FRAME_STRIDE);
    const depth = (t: number) => {
      a(t, bodies); worldSegments(proxies, bodies, 0, segA);
      b(t, bodies); worldSegments(proxies, bodies, 0, segB);
      return deepestOverlap(proxies, segA, segB).depth;
    };
    expect(depth(c!.freeTime)).toBeLessThanOrEqual(0);
    expect(depth(c!.time)).toBeGreaterThan(0);
    // ... and at the 30 fps frames alone nothing touches: a non-swept check would step over it.
    for (let k = 0; k <= 6; k++) expect(depth(k / 30), `frame ${k}`).toBeLessThanOrEqual(0);
  });
});

describe('the strike distance', () => {
  /** The full scan on the 1 cm grid: every distance measured. */
  function fullScan(
    proxies: Float64Array, body: number, strikeSeg: Float64Array[], targetSeg: Float64Array[], dx: number, dz: number, depth: number, minD: number, maxD: number,
  ): { distance: number; depth: number; measured: number } {
    let bestD = minD, bestDepth = -Infinity, measured = 0;
    for (let d = maxD; d >= minD - 1e-9; d -= 0.01) {
      const r = strikeDepthAt(proxies, body, strikeSeg, targetSeg, dx, dz, d);
      measured++;
      if (r >= depth) return { distance: d, depth: r, measured };
      if (r > bestDepth) {
        bestDepth = r; bestD = d;
      }
    }
    return { distance: bestD, depth: bestDepth, measured };
  }

  test('is the full scan\'s, bit for bit, for goals it reaches and goals it does not', () => {
    const proxies = capsuleProxies(HUMANOID);
    const r = rng(5);
    const segsOf = (name: string, from: number, frames: number, yaw: number): Float64Array[] => {
      const c = clip(name), out: Float64Array[] = [], bodies = new Float64Array(BODY_FRAME_STRIDE);
      const cs = Math.cos(yaw), sn = Math.sin(yaw);
      for (let k = 0; k < frames; k++) {
        const f = Math.min(c.frameCount - 1, from + k);
        bodies.set(c.bodies.subarray(f * BODY_FRAME_STRIDE, (f + 1) * BODY_FRAME_STRIDE));
        const seg = new Float64Array(6 * BODY_COUNT);
        worldSegments(proxies, bodies, 0, seg);
        // Turned about the clip's first root, on the ground.
        const ox = c.bodies[0]!, oz = c.bodies[2]!;
        for (let e = 0; e < seg.length; e += 3) {
          const x = seg[e]! - ox, z = seg[e + 2]! - oz;
          seg[e] = cs * x + sn * z;
          seg[e + 2] = -sn * x + cs * z;
        }
        out.push(seg);
      }
      return out;
    };
    let reached = 0, missed = 0, fullMeasured = 0;
    for (const name of ['humanoid3d_kick', 'humanoid3d_punch', 'humanoid3d_spinkick']) {
      const s = findStrike(clip(name), 0);
      const f0 = Math.max(0, Math.round(s.clipTime * clip(name).fps) - 3);
      for (let n = 0; n < 24; n++) {
        const strikeSeg = segsOf(name, f0, 7, 0);
        const targetSeg = segsOf('humanoid3d_walk', Math.floor(r() * 20), 7, r() * 2 * Math.PI);
        // Along the strike (from the pelvis toward the striking body at its moment), give or take 0.4 rad.
        const m = strikeSeg[3]!, b6 = 6 * s.body;
        const h = Math.atan2(m[b6]! + m[b6 + 3]! - m[0]! - m[3]!, m[b6 + 2]! + m[b6 + 5]! - m[2]! - m[5]!) + (r() - 0.5) * 0.8;
        const dx = Math.sin(h), dz = Math.cos(h);
        for (const goal of [-0.3, 0, 0.03, 0.06, 0.1, 0.2, 0.5]) {
          const want = fullScan(proxies, s.body, strikeSeg, targetSeg, dx, dz, goal, 0.3, 2.5);
          const got = strikeDistance(proxies, s.body, strikeSeg, targetSeg, dx, dz, goal, 0.3, 2.5);
          expect(got).toEqual({ distance: want.distance, depth: want.depth });
          if (want.depth >= goal) reached++;
          else missed++;
          fullMeasured += want.measured;
        }
      }
    }
    expect(reached).toBeGreaterThan(100);
    expect(missed).toBeGreaterThan(100);
    expect(fullMeasured).toBeGreaterThan(10000);
  });
});
