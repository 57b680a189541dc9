/**
 * Strikes that land: the striking body found from the motion, a scene placed so that it reaches
 * the trunk or head first, and a contact check that cannot step over a fast limb.
 */
import { beforeAll, describe, expect, test } from 'vitest';
import { BODY_FRAME_STRIDE, BODY_NAMES, MIRROR_BODY } from '../../src/core/character/layout.ts';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import type { MotionLibrary } from '../../src/core/motion/clip.ts';
import { loadShippedLibrary } from '../../src/core/motion/node-library.ts';
import { sweptFirstContact, type BodySource } from '../../src/core/response/contact.ts';
import { capsuleProxies, deepestOverlap, worldSegments } from '../../src/core/response/proxies.ts';
import { isStrikeContact, placeSceneApart } from '../../src/core/response/scene.ts';
import { findStrike } from '../../src/core/response/strike.ts';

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
