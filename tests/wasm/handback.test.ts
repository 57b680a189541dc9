/**
 * The hand-back (ResponseResult.handBack) and the warm start (Responder.ready), on the real
 * module and the shipped library: every frame after the transition is the found clip at the
 * stated clip time under the stated placement, for a strike and for a game's own hit; and a
 * responder that ran its warm-up responses computes bit for bit what a cold one does, and those
 * warm-ups' strikes land.
 */
import { readFileSync } from 'node:fs';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { POSE_STRIDE, VEL_STRIDE } from '../../src/core/character/layout.ts';
import type { MotionLibrary } from '../../src/core/motion/clip.ts';
import { loadShippedLibrary } from '../../src/core/motion/node-library.ts';
import { quatAngleBetween } from '../../src/core/motion/quat.ts';
import { samplePose, samplePoseVelocity } from '../../src/core/motion/sample.ts';
import { createLocalResponder } from '../../src/core/response/local.ts';
import { headingOf, placePose } from '../../src/core/response/placement.ts';
import type { Responder } from '../../src/core/response/responder.ts';
import { findStrike } from '../../src/core/response/strike.ts';
import { SEGMENT, type ResponseResult } from '../../src/core/response/types.ts';
import { warmUpStrikes } from '../../src/core/response/warm.ts';
import { WASM_PATH } from './load.ts';

const SCENARIO = { attackerClip: 'humanoid3d_kick', recipientClip: 'humanoid3d_walk', recipientHold: true, facingDeg: 45 };

let library: MotionLibrary;
let responder: Responder;

beforeAll(async () => {
  library = await loadShippedLibrary();
  responder = createLocalResponder({ library, physicsSource: readFileSync(WASM_PATH) });
});

afterAll(() => responder?.free());

/** Checks that the frames from handBack.fromFrame on are its clip, at its times, under its placement. */
function expectHandBack(r: ResponseResult): void {
  const h = r.handBack!;
  expect(h).not.toBeNull();
  expect(h.clip).toBe(r.laterHits.length ? r.laterHits[r.laterHits.length - 1]!.match.clip : r.match!.clip);
  const clip = library.clips.find((c) => c.name === h.clip)!;
  expect(h.mirrored).toBe(clip.mirrored);
  expect(h.clipTimes.length).toBe(r.frameCount - h.fromFrame);
  expect(h.clipTimes.length).toBeGreaterThan(3);
  expect(r.recipient.segment[h.fromFrame - 1]).toBe(SEGMENT.Transition);
  for (let k = h.fromFrame; k < r.frameCount; k++) expect(r.recipient.segment[k]).toBe(SEGMENT.After);
  const want = new Float32Array(POSE_STRIDE);
  for (let i = 0; i < h.clipTimes.length; i++) {
    samplePose(clip, h.clipTimes[i]!, want);
    placePose(h.placement, want);
    const o = (h.fromFrame + i) * POSE_STRIDE;
    const got = r.recipient.poses;
    expect(Math.abs(got[o]! - want[0]!)).toBeLessThan(1e-4);
    expect(Math.abs(got[o + 2]! - want[2]!)).toBeLessThan(1e-4);
    // Only ever lifted out of the ground, never lowered.
    expect(got[o + 1]!).toBeGreaterThan(want[1]! - 1e-5);
    expect(got[o + 1]! - want[1]!).toBeLessThan(0.1);
    for (let q = 3; q < POSE_STRIDE; q += 4) expect(quatAngleBetween(got, o + q, want, q)).toBeLessThan(1e-3);
  }
  // The clip time at the last frame, and the root's place there.
  expect(h.clipTime).toBeCloseTo(h.clipTimes[h.clipTimes.length - 1]!, 5);
  const last = (r.frameCount - 1) * POSE_STRIDE;
  expect(h.position).toEqual([r.recipient.poses[last], r.recipient.poses[last + 1], r.recipient.poses[last + 2]]);
  expect(h.heading).toBeCloseTo(headingOf(r.recipient.poses, last + 3), 9);
}

describe('hand-back', () => {
  it('a strike: the frames after the transition are the found clip at the stated times and placement', async () => {
    const r = await responder.respond(SCENARIO);
    expect(r.contact).toBe(true);
    expectHandBack(r);
  });

  it('a game\'s own hit: the same, from the first frame after the transition', async () => {
    const walk = library.clips.find((c) => c.name === 'humanoid3d_walk')!;
    const pose = new Float32Array(POSE_STRIDE), velocity = new Float32Array(VEL_STRIDE);
    samplePose(walk, 0.4, pose);
    samplePoseVelocity(walk, 0.4, velocity);
    const r = await responder.respondToImpulse({
      pose, velocity, recipientClip: 'humanoid3d_walk', recipientTime: 0.4, body: 2, point: [pose[0]!, 1.3, pose[2]!], impulse: [0, 0, -60],
    });
    expectHandBack(r);
    expect(r.handBack!.fromFrame).toBe(Math.round((r.transition!.end - r.transition!.start) * r.fps) + 1);
  });

  it('no contact: no hand-back', async () => {
    const r = await responder.respond({ ...SCENARIO, distance: 5 });
    expect(r.contact).toBe(false);
    expect(r.handBack).toBeNull();
  });
});

describe('warm start', () => {
  it('ready() runs its warm-up responses, after which a response is bit-identical to a cold responder\'s', async () => {
    const warm = createLocalResponder({ library, physicsSource: readFileSync(WASM_PATH) });
    const cold = createLocalResponder({ library, physicsSource: readFileSync(WASM_PATH) });
    try {
      await warm.ready();
      await warm.ready();
      const [a, b] = [await warm.respond(SCENARIO), await cold.respond(SCENARIO)];
      expect(a.frameCount).toBe(b.frameCount);
      expect(Buffer.from(a.recipient.poses.buffer).equals(Buffer.from(b.recipient.poses.buffer))).toBe(true);
      expect(Buffer.from(a.attacker.poses.buffer).equals(Buffer.from(b.attacker.poses.buffer))).toBe(true);
    } finally {
      warm.free();
      cold.free();
    }
  });

  it('the warm-up strikes land: the clip with the library\'s fastest hand or foot meets another clip, from the front and the side, with a blow', async () => {
    const scenes = warmUpStrikes(library);
    expect(scenes.map((s) => s.facingDeg)).toEqual([0, 90]);
    const fastest = Math.max(...library.clips.map((c) => findStrike(c, 0).peakSpeed));
    for (const s of scenes) {
      expect(findStrike(library.clips.find((c) => c.name === s.attackerClip)!, 0).peakSpeed).toBe(fastest);
      expect(s.recipientClip).not.toBe(s.attackerClip);
      const r = await responder.respond(s);
      expect(r.contact).toBe(true);
      expect(Math.hypot(...r.blow!.impulse)).toBeGreaterThan(10); // N s: a blow, not a touch
    }
    expect(warmUpStrikes({ ...library, clips: library.clips.slice(0, 1) })).toEqual([]);
  });
});

describe('per-call clip filter', () => {
  const names = (r: ResponseResult) => [r.match!.clip, ...r.match!.alternatives.map((a) => a.clip)];

  it('mirrored: false finds no mirrored copy where the whole library finds one', async () => {
    let mirroredFound: string | null = null;
    for (const facingDeg of [45, 135, 90, 0]) {
      const all = await responder.respond({ ...SCENARIO, facingDeg });
      if (!names(all).some((n) => library.clips.find((c) => c.name === n)!.mirrored)) continue;
      mirroredFound = all.match!.clip;
      const own = await responder.respond({ ...SCENARIO, facingDeg }, { mirrored: false });
      expect(own.contact).toBe(true);
      for (const n of names(own)) expect(library.clips.find((c) => c.name === n)!.mirrored, n).toBe(false);
      expect(own.handBack!.mirrored).toBe(false);
      break;
    }
    expect(mirroredFound, 'no scenario tried found a mirrored clip').not.toBeNull();
  });

  it('clips by name or by a test: every match is one of them; a filter that allows every clip changes nothing', async () => {
    const byName = await responder.respond(SCENARIO, { clips: ['humanoid3d_walk', 'humanoid3d_run', 'humanoid3d_getup_faceup'] });
    for (const n of names(byName)) expect(['humanoid3d_walk', 'humanoid3d_run', 'humanoid3d_getup_faceup']).toContain(n);
    const byTest = await responder.respond(SCENARIO, { clips: (c) => c.name.startsWith('walker/') });
    for (const n of names(byTest)) expect(n.startsWith('walker/'), n).toBe(true);
    const plain = await responder.respond(SCENARIO);
    const everything = await responder.respond(SCENARIO, { clips: () => true });
    expect(Buffer.from(everything.recipient.poses.buffer).equals(Buffer.from(plain.recipient.poses.buffer))).toBe(true);
  });

  it('refuses a name not in the library and a filter that allows nothing, by name', async () => {
    await expect(responder.respond(SCENARIO, { clips: ['humanoid3d_walk', 'no_such_clip'] })).rejects.toThrow(/^Burst\.Respond: clips: no clip "no_such_clip" in the library/);
    await expect(responder.respond(SCENARIO, { clips: () => false })).rejects.toThrow(/^Burst\.Respond: clips: the filter allows no clip of the library's 40/);
  });
});

describe('placed in the world', () => {
  it('place turns and moves the whole response: frames, roots, blow and hand-back alike', async () => {
    const place = { x: 12, z: -4, yaw: 2.2 };
    const [plain, placed] = [await responder.respond(SCENARIO), await responder.respond(SCENARIO, { place })];
    const want = plain.recipient.poses.slice();
    for (let o = 0; o < want.length; o += POSE_STRIDE) placePose(place, want, o);
    expect(Buffer.from(placed.recipient.poses.buffer).equals(Buffer.from(want.buffer))).toBe(true);
    const wantA = plain.attacker.poses.slice();
    for (let o = 0; o < wantA.length; o += POSE_STRIDE) placePose(place, wantA, o);
    expect(Buffer.from(placed.attacker.poses.buffer).equals(Buffer.from(wantA.buffer))).toBe(true);
    // The hand-back's composed placement is the one the placed frames show.
    expectHandBack(placed);
    expect(placed.handBack!.clip).toBe(plain.handBack!.clip);
    // The attacker started at the scene's origin: now at (12, -4); the blow keeps its size.
    expect(placed.attacker.poses[0]! - 12).toBeCloseTo(plain.attacker.poses[0]! * Math.cos(2.2) + plain.attacker.poses[2]! * Math.sin(2.2), 5);
    const [bx, , bz] = plain.blow!.impulse, [px, , pz] = placed.blow!.impulse;
    expect(Math.hypot(px, pz)).toBeCloseTo(Math.hypot(bx, bz), 9);
    await expect(responder.respond(SCENARIO, { place: { x: 1, z: Number.NaN, yaw: 0 } })).rejects.toThrow(/^Burst\.Respond: place: expected \{ x, z, yaw \}/);
  });
});
