import { beforeAll, describe, expect, test } from 'vitest';
import { BODY_COUNT, BODY_FRAME_STRIDE, BODY_STRIDE, JOINT_COUNT, POSE_JOINT_ROT, POSE_ROOT_ROT, POSE_STRIDE } from '../../src/core/character/layout.ts';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import type { Clip } from '../../src/core/motion/clip.ts';
import { computeBodyTransforms } from '../../src/core/motion/fk.ts';
import { loadShippedLibrary } from '../../src/core/motion/node-library.ts';
import { quatAngleBetween, quatFromAxisAngle, quatMul, quatRotate } from '../../src/core/motion/quat.ts';
import { DETECT_REACH, IK_SOFTNESS, LEG_PARTS, lockFeet, twoBoneIk, type Leg } from '../../src/core/response/feet.ts';
import { bodyLowestY, footSkate, frameLowestY } from '../../src/core/response/quality.ts';
import { keepAboveGround, LIFT_HOVER } from '../../src/core/response/assemble.ts';
import { liftSwingFeet, SETTLE_FRAMES, settleOnGround, standOnGround, stepFeet, SUPPORT_HEIGHT, SWING_HEIGHT, SWING_LIFT_RATE } from '../../src/core/response/swing.ts';

import { rng } from './search.fixture.ts';

const MM = 1e-3;
const LEGS: Leg[] = ['right', 'left'];

let walk: Clip;
let clips: Clip[];
beforeAll(async () => {
  const lib = await loadShippedLibrary();
  clips = lib.clips;
  walk = lib.clips.find((c) => c.name === 'humanoid3d_walk')!;
});

function poseOf(clip: Clip, frame: number): Float32Array {
  return clip.poses.slice(frame * POSE_STRIDE, (frame + 1) * POSE_STRIDE);
}

function fk(poses: Float32Array, frames = 1): Float64Array {
  const out = new Float64Array(frames * BODY_FRAME_STRIDE);
  computeBodyTransforms(HUMANOID, poses, frames, out);
  return out;
}

function at(bodies: Float64Array, b: number, frame = 0): [number, number, number] {
  const o = frame * BODY_FRAME_STRIDE + b * BODY_STRIDE;
  return [bodies[o]!, bodies[o + 1]!, bodies[o + 2]!];
}

const sub = (a: number[], b: number[]): [number, number, number] => [a[0]! - b[0]!, a[1]! - b[1]!, a[2]! - b[2]!];
const dot = (a: number[], b: number[]): number => a[0]! * b[0]! + a[1]! * b[1]! + a[2]! * b[2]!;
const cross = (a: number[], b: number[]): [number, number, number] => [a[1]! * b[2]! - a[2]! * b[1]!, a[2]! * b[0]! - a[0]! * b[2]!, a[0]! * b[1]! - a[1]! * b[0]!];
const len = (a: number[]): number => Math.hypot(a[0]!, a[1]!, a[2]!);
const scale = (a: number[], s: number): [number, number, number] => [a[0]! * s, a[1]! * s, a[2]! * s];
/** The part of v perpendicular to the unit vector d. */
const perp = (v: number[], d: number[]): [number, number, number] => sub(v, scale(d, dot(v, d)));

function legLength(leg: Leg): number {
  const p = LEG_PARTS[leg];
  return len(HUMANOID.bodies[p.shin]!.jointOffset) + len(HUMANOID.bodies[p.foot]!.jointOffset);
}

/** World forward (+Z of its frame) of body b in a frame of body transforms. */
function forwardOf(bodies: Float64Array, b: number, frame = 0): [number, number, number] {
  const o = frame * BODY_FRAME_STRIDE + b * BODY_STRIDE;
  const x = bodies[o + 3]!, y = bodies[o + 4]!, z = bodies[o + 5]!, w = bodies[o + 6]!;
  return [2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)];
}

/** Indices of the floats in a pose that twoBoneIk may change for `leg`. */
function legFloats(leg: Leg): Set<number> {
  const s = new Set<number>();
  const p = LEG_PARTS[leg];
  for (const j of [p.hip, p.knee, p.ankle]) for (let c = 0; c < 4; c++) s.add(POSE_JOINT_ROT + 4 * j + c);
  return s;
}

function expectUnitQuats(poses: Float32Array, frames: number): void {
  for (let k = 0; k < frames; k++) {
    for (let q = 0; q <= JOINT_COUNT; q++) {
      const o = k * POSE_STRIDE + (q === 0 ? POSE_ROOT_ROT : POSE_JOINT_ROT + 4 * (q - 1));
      const n = Math.hypot(poses[o]!, poses[o + 1]!, poses[o + 2]!, poses[o + 3]!);
      expect(Math.abs(n - 1)).toBeLessThan(1e-5);
    }
  }
}

describe('twoBoneIk', () => {
  test('reaches a reachable target within 1 mm and moves nothing but the leg, the foot keeping its rotation', () => {
    const r = rng(11);
    let solved = 0;
    for (const frame of [0, 6, 12, 18, 24, 30]) {
      for (const leg of LEGS) {
        const p = LEG_PARTS[leg];
        const before = poseOf(walk, frame);
        const b0 = fk(before);
        const hip = at(b0, p.thigh);
        for (let trial = 0; trial < 8; trial++) {
          const target = sub(at(b0, p.foot), [(r() - 0.5) * 0.3, (r() - 0.5) * 0.3, (r() - 0.5) * 0.3]);
          const dist = len(sub(target, hip));
          if (dist > legLength(leg) - IK_SOFTNESS - MM || dist < 0.3) continue;
          const pose = before.slice();
          expect(twoBoneIk(HUMANOID, pose, 0, leg, target)).toBeLessThan(1e-9);
          const b1 = fk(pose);
          expect(len(sub(at(b1, p.foot), target))).toBeLessThan(MM);
          // The foot keeps its world rotation.
          expect(quatAngleBetween(b1, p.foot * BODY_STRIDE + 3, b0, p.foot * BODY_STRIDE + 3)).toBeLessThan(1e-4);
          // Only the leg's three joint rotations changed; every body off the leg is exactly where it was.
          const mine = legFloats(leg);
          for (let i = 0; i < POSE_STRIDE; i++) if (!mine.has(i)) expect(pose[i]).toBe(before[i]);
          for (let b = 0; b < BODY_COUNT; b++) {
            if (b === p.thigh || b === p.shin || b === p.foot) continue;
            for (let c = 0; c < BODY_STRIDE; c++) expect(b1[b * BODY_STRIDE + c]).toBe(b0[b * BODY_STRIDE + c]);
          }
          expectUnitQuats(pose, 1);
          solved++;
        }
      }
    }
    expect(solved).toBeGreaterThan(40);
  });

  test('takes the foot rotation it is given', () => {
    const pose = poseOf(walk, 0);
    const b0 = fk(pose);
    const p = LEG_PARTS.left;
    const rot = new Float64Array(4);
    quatFromAxisAngle(0, 1, 0, 0.4, rot, 0);
    const target = sub(at(b0, p.foot), [0.03, -0.02, 0.05]);
    twoBoneIk(HUMANOID, pose, 0, 'left', target, 0, rot, 0);
    const b1 = fk(pose);
    expect(len(sub(at(b1, p.foot), target))).toBeLessThan(MM);
    expect(quatAngleBetween(b1, p.foot * BODY_STRIDE + 3, rot, 0)).toBeLessThan(1e-4);
  });

  test('keeps the knee in its bending plane and in front of the hip-ankle line', () => {
    const r = rng(5);
    for (const frame of [3, 6, 9, 24, 27]) {
      for (const leg of LEGS) {
        const p = LEG_PARTS[leg];
        const before = poseOf(walk, frame);
        const b0 = fk(before);
        const hip = at(b0, p.thigh), knee = at(b0, p.shin), ankle = at(b0, p.foot);
        const reach = sub(ankle, hip);
        const bend = perp(sub(knee, hip), scale(reach, 1 / len(reach)));
        if (len(bend) < 0.02) continue; // straight legs: the next test
        const normal = scale(cross(sub(knee, hip), reach), 1 / len(cross(sub(knee, hip), reach)));
        for (let trial = 0; trial < 6; trial++) {
          // A target in the leg's plane (a mix of the reach and the knee's direction), shorter or longer.
          const along = 0.85 + 0.15 * r(), off = r() - 0.5;
          const target = [0, 1, 2].map((c) => hip[c]! + reach[c]! * along + bend[c]! * off) as [number, number, number];
          const pose = before.slice();
          twoBoneIk(HUMANOID, pose, 0, leg, target);
          const b1 = fk(pose);
          const k1 = sub(at(b1, p.shin), hip);
          expect(Math.abs(dot(k1, normal))).toBeLessThan(1e-4);
          const toT = sub(target, hip);
          const bend1 = perp(k1, scale(toT, 1 / len(toT)));
          expect(dot(bend1, bend)).toBeGreaterThan(0);
          expect(dot(bend1, forwardOf(b1, 0))).toBeGreaterThan(0);
        }
      }
    }
  });

  test('bends a straight or overstretched leg forward', () => {
    for (const backBend of [0, -0.05]) {
      for (const leg of LEGS) {
        const p = LEG_PARTS[leg];
        const pose = poseOf(walk, 0);
        // Straight (or, at -0.05 rad, overstretched) knee, the thigh hanging from the pelvis.
        quatFromAxisAngle(1, 0, 0, backBend, pose, POSE_JOINT_ROT + 4 * p.knee);
        const b0 = fk(pose);
        const hip = at(b0, p.thigh), ankle = at(b0, p.foot);
        // 10 cm closer to the hip along the leg: the knee has to bend.
        const reach = sub(ankle, hip);
        const target = [0, 1, 2].map((c) => ankle[c]! - (0.1 * reach[c]!) / len(reach)) as [number, number, number];
        twoBoneIk(HUMANOID, pose, 0, leg, target);
        const b1 = fk(pose);
        expect(len(sub(at(b1, p.foot), target))).toBeLessThan(MM);
        const toT = scale(reach, 1 / len(reach));
        const bend1 = perp(sub(at(b1, p.shin), hip), toT);
        // The shortened leg's knee sits well off the line, in front of it: toward the thigh's own
        // forward (+Z of its frame), and the pelvis's.
        expect(len(bend1)).toBeGreaterThan(0.1);
        expect(dot(bend1, forwardOf(b0, p.thigh)) / len(bend1)).toBeGreaterThan(0.99);
        expect(dot(bend1, forwardOf(b0, 0)) / len(bend1)).toBeGreaterThan(0.5);
      }
    }
  });

  test('straightens softly toward an unreachable target and points at it', () => {
    const leg: Leg = 'right';
    const p = LEG_PARTS[leg];
    const base = poseOf(walk, 0);
    quatFromAxisAngle(1, 0, 0, 0.5, base, POSE_JOINT_ROT + 4 * p.knee); // knee bent 29 degrees
    const b0 = fk(base);
    const hip = at(b0, p.thigh);
    const dir = [0.2, -0.95, 0.25];
    const unit = scale(dir, 1 / len(dir));
    const lmax = legLength(leg);
    let prevAngle = Infinity, worstStep = 0;
    for (let dist = lmax - 0.03; dist <= lmax + 0.1 + 1e-9; dist += MM) {
      const pose = base.slice();
      const target = [0, 1, 2].map((c) => hip[c]! + unit[c]! * dist) as [number, number, number];
      const short = twoBoneIk(HUMANOID, pose, 0, leg, target);
      const b1 = fk(pose);
      const reach = sub(at(b1, p.foot), hip);
      // Pointing at the target, never longer than the leg, and the shortfall it reports is the real one.
      expect(Math.acos(Math.min(1, dot(reach, unit) / len(reach)))).toBeLessThan(1e-4);
      expect(len(reach)).toBeLessThanOrEqual(lmax + 1e-6);
      expect(Math.abs(len(sub(at(b1, p.foot), target)) - short)).toBeLessThan(1e-5);
      const thigh = sub(at(b1, p.shin), hip), shin = sub(at(b1, p.foot), at(b1, p.shin));
      const angle = Math.acos(Math.min(1, dot(thigh, shin) / (len(thigh) * len(shin))));
      expect(angle).toBeLessThanOrEqual(prevAngle + 1e-6);
      if (prevAngle !== Infinity) worstStep = Math.max(worstStep, prevAngle - angle);
      prevAngle = angle;
    }
    // Straight at the end, 10 cm out of reach...
    expect(prevAngle).toBeLessThan(0.01);
    // ...but it got there smoothly: a hard clamp turns the knee by 0.1 rad in the last millimetre.
    expect(worstStep).toBeLessThan(0.02);
  });

  test('leaves the pose alone on a non-finite target', () => {
    const pose = poseOf(walk, 0);
    const before = pose.slice();
    expect(twoBoneIk(HUMANOID, pose, 0, 'left', [NaN, 0, 0])).toBeNaN();
    expect(Array.from(pose)).toEqual(Array.from(before));
  });
});

/** A point given in body b's frame, in the world, at frame k of `bodies`. */
function worldPoint(bodies: Float64Array, b: number, k: number, p: number[]): [number, number, number] {
  const o = k * BODY_FRAME_STRIDE + b * BODY_STRIDE;
  const out = new Float64Array(3);
  quatRotate(bodies, o + 3, p, 0, out, 0);
  return [bodies[o]! + out[0]!, bodies[o + 1]! + out[1]!, bodies[o + 2]! + out[2]!];
}

/**
 * Horizontal slide (metres) over the step k-1 -> k of the foot's contact point: the corner of its
 * box lowest at frame k-1. A foot rolling over an edge does not slide.
 */
function contactSlide(bodies: Float64Array, foot: number, k: number): number {
  const shape = HUMANOID.bodies[foot]!.shape;
  if (shape.kind !== 'box') throw new Error('the humanoid has box feet');
  let best: number[] = [], low = Infinity;
  for (let i = 0; i < 8; i++) {
    const p = [0, 1, 2].map((c) => shape.center[c]! + ((i >> c) & 1 ? 1 : -1) * shape.halfExtents[c]!);
    const y = worldPoint(bodies, foot, k - 1, p)[1];
    if (y < low) { low = y; best = p; }
  }
  const a = worldPoint(bodies, foot, k - 1, best), b = worldPoint(bodies, foot, k, best);
  return Math.hypot(b[0] - a[0], b[2] - a[2]);
}

/** Sum over consecutive frames of the ankle's horizontal travel, metres. */
function slide(bodies: Float64Array, foot: number, from: number, to: number): number {
  let s = 0;
  for (let k = from + 1; k <= to; k++) {
    const a = at(bodies, foot, k - 1), b = at(bodies, foot, k);
    s += Math.hypot(b[0] - a[0], b[2] - a[2]);
  }
  return s;
}

/** `frames` copies of `pose` with the root moved by `step` (metres) a frame, the last one unmoved. */
function slidingRun(pose: Float32Array, frames: number, step: [number, number, number]): Float32Array {
  const out = new Float32Array(frames * POSE_STRIDE);
  for (let k = 0; k < frames; k++) {
    out.set(pose, k * POSE_STRIDE);
    for (let c = 0; c < 3; c++) out[k * POSE_STRIDE + c]! += step[c]! * (k - frames + 1);
  }
  return out;
}

describe('lockFeet', () => {
  test('holds both planted feet of a sliding stance and leaves the last frame bit-identical', () => {
    const frames = 12;
    const poses = slidingRun(poseOf(walk, 0), frames, [0.01, 0, 0]);
    const input = poses.slice();
    const b0 = fk(poses, frames);
    const res = lockFeet(HUMANOID, poses, frames, { fps: 30 });
    const b1 = fk(poses, frames);
    expect(res.lockedFrames).toEqual([frames, frames]);
    for (const leg of LEGS) {
      const foot = LEG_PARTS[leg].foot;
      expect(slide(b0, foot, 0, frames - 1)).toBeGreaterThan(0.1);
      expect(slide(b1, foot, 0, frames - 1)).toBeLessThan(0.01);
    }
    expect(res.maxCorrection).toBeGreaterThan(0.1);
    const last = (frames - 1) * POSE_STRIDE;
    expect(Array.from(poses.subarray(last))).toEqual(Array.from(input.subarray(last)));
    // The root and every joint off the legs as they were.
    const legs = new Set([...legFloats('right'), ...legFloats('left')]);
    for (let k = 0; k < frames; k++) for (let i = 0; i < POSE_STRIDE; i++) if (!legs.has(i)) expect(poses[k * POSE_STRIDE + i]).toBe(input[k * POSE_STRIDE + i]);
    expectUnitQuats(poses, frames);
  });

  test('does not touch a foot in the air', () => {
    const frames = 12;
    const poses = slidingRun(poseOf(walk, 24), frames, [0, 0, 0.01]); // right foot 10 cm up
    const input = poses.slice();
    const b0 = fk(poses, frames);
    const res = lockFeet(HUMANOID, poses, frames, { fps: 30 });
    const b1 = fk(poses, frames);
    expect(res.lockedFrames).toEqual([0, frames]);
    const right = legFloats('right');
    for (let k = 0; k < frames; k++) for (const i of right) expect(poses[k * POSE_STRIDE + i]).toBe(input[k * POSE_STRIDE + i]);
    expect(slide(b0, LEG_PARTS.left.foot, 0, frames - 1)).toBeGreaterThan(0.1);
    expect(slide(b1, LEG_PARTS.left.foot, 0, frames - 1)).toBeLessThan(0.01);
  });

  test('on a walk with a drifting root: planted feet hold, corrections ease in and out, no sole pushed into the ground', () => {
    const frames = walk.frameCount;
    const poses = walk.poses.slice(0, frames * POSE_STRIDE);
    for (let k = 0; k < frames; k++) poses[k * POSE_STRIDE]! += 0.006 * (k - frames + 1);
    const input = poses.slice();
    const b0 = fk(poses, frames);
    const res = lockFeet(HUMANOID, poses, frames, { fps: walk.fps });
    const b1 = fk(poses, frames);
    expect(res.lockedFrames[0]).toBeGreaterThan(5);
    expect(res.lockedFrames[1]).toBeGreaterThan(5);
    expect(res.lockedFrames[0]).toBeLessThan(frames);
    let before = 0, after = 0;
    for (const leg of LEGS) {
      const foot = LEG_PARTS[leg].foot;
      for (let k = 1; k < frames; k++) {
        // The contact point's slide while planted in the input: sole low, and the ankle slow (the
        // swing foot passes low too, at 3 m/s).
        const a0 = at(b0, foot, k - 1), c0 = at(b0, foot, k);
        const low = (b: Float64Array, f: number) => bodyLowestY(HUMANOID, b, f * BODY_FRAME_STRIDE, foot) < 0.03;
        if (low(b0, k - 1) && low(b0, k) && Math.hypot(c0[0] - a0[0], c0[2] - a0[2]) < 0.5 / walk.fps) {
          before += contactSlide(b0, foot, k);
          after += contactSlide(b1, foot, k);
        }
        // No sole goes lower than the ground or than it was.
        const s0 = bodyLowestY(HUMANOID, b0, k * BODY_FRAME_STRIDE, foot), s1 = bodyLowestY(HUMANOID, b1, k * BODY_FRAME_STRIDE, foot);
        expect(s1).toBeGreaterThanOrEqual(Math.min(0, s0) - 1e-4);
      }
      // The correction changes gradually: no frame takes more than 40% of the largest one at once
      // (without the easing, a run's edge takes all of it).
      const corr = Array.from({ length: frames }, (_, k) => len(sub(at(b1, foot, k), at(b0, foot, k))));
      const most = Math.max(...corr);
      for (let k = 1; k < frames; k++) expect(Math.abs(corr[k]! - corr[k - 1]!)).toBeLessThan(0.4 * most + MM);
    }
    // What is left is at the runs' edges, where the lock eases in and out.
    expect(before).toBeGreaterThan(0.2);
    expect(after).toBeLessThan(0.4 * before);
    const last = (frames - 1) * POSE_STRIDE;
    expect(Array.from(poses.subarray(last))).toEqual(Array.from(input.subarray(last)));
    expectUnitQuats(poses, frames);
  });

  test('a foot that lands, stands and lifts off: held while it stands, the correction faded in the air on either side', () => {
    const frames = 20;
    const poses = slidingRun(poseOf(walk, 0), frames, [0.01, 0, 0]);
    const knee = POSE_JOINT_ROT + 4 * LEG_PARTS.right.knee;
    const bend = new Float64Array(4);
    for (let k = 0; k < frames; k++) {
      // The right knee bent up to 1 rad (the foot 19 cm up) before frame 7 and after frame 12.
      const t = k < 7 ? (7 - k) / 4 : k > 12 ? (k - 12) / 4 : 0;
      const a = Math.min(1, t);
      quatFromAxisAngle(1, 0, 0, a * a * (3 - 2 * a), bend, 0);
      quatMul(poses, k * POSE_STRIDE + knee, bend, 0, poses, k * POSE_STRIDE + knee);
    }
    const input = poses.slice();
    const b0 = fk(poses, frames);
    const res = lockFeet(HUMANOID, poses, frames, { fps: 30 });
    const b1 = fk(poses, frames);
    const foot = LEG_PARTS.right.foot;
    // Frame 7 is flat but the foot is still coming down fast: the run is 8..12 (frame 12 is as
    // flat, and the foot leaves it slower than it came).
    expect(res.lockedFrames[0]).toBe(5);
    expect(slide(b0, foot, 8, 12)).toBeGreaterThan(0.039);
    expect(slide(b1, foot, 8, 12)).toBeLessThan(0.002);
    // Without easing, the frame after the run would drop the whole correction (4 cm) at once.
    const corr = Array.from({ length: frames }, (_, k) => len(sub(at(b1, foot, k), at(b0, foot, k))));
    const most = Math.max(...corr);
    expect(most).toBeGreaterThan(0.039);
    for (let k = 1; k < frames; k++) expect(Math.abs(corr[k]! - corr[k - 1]!)).toBeLessThan(0.4 * most);
    expect(corr[0]).toBe(0);
    const last = (frames - 1) * POSE_STRIDE;
    expect(Array.from(poses.subarray(last))).toEqual(Array.from(input.subarray(last)));
  });

  test('with keepFirstFrame leaves frame 0 alone too and eases in from it', () => {
    const frames = 12;
    const poses = slidingRun(poseOf(walk, 0), frames, [0.01, 0, 0]);
    const input = poses.slice();
    lockFeet(HUMANOID, poses, frames, { fps: 30, keepFirstFrame: true });
    expect(Array.from(poses.subarray(0, POSE_STRIDE))).toEqual(Array.from(input.subarray(0, POSE_STRIDE)));
    const b0 = fk(input, frames), b1 = fk(poses, frames);
    for (const leg of LEGS) {
      const foot = LEG_PARTS[leg].foot;
      // Held from frame 5 on (four easing frames), and no pop on the way there.
      expect(slide(b1, foot, 5, frames - 1)).toBeLessThan(0.005);
      for (let k = 1; k < frames; k++) {
        const c = len(sub(at(b1, foot, k), at(b0, foot, k))), cp = len(sub(at(b1, foot, k - 1), at(b0, foot, k - 1)));
        expect(Math.abs(c - cp)).toBeLessThan(0.05);
      }
    }
  });

  test('over every clip of the library, drifted and turned: finite unit rotations, the legs only, the last frame exact', () => {
    const r = rng(3);
    const frames = 16;
    let locked = 0, changed = 0;
    for (const clip of clips) {
      for (let start = 0; start + frames <= clip.frameCount; start += 23) {
        const poses = clip.poses.slice(start * POSE_STRIDE, (start + frames) * POSE_STRIDE);
        // A root drift of up to 2 cm a frame and a turn of up to 0.1 rad over the run, as a blend makes.
        const dx = (r() - 0.5) * 0.04, dz = (r() - 0.5) * 0.04, turn = (r() - 0.5) * 0.2;
        const q = new Float64Array(4);
        for (let k = 0; k < frames; k++) {
          const o = k * POSE_STRIDE;
          poses[o]! += dx * (k - frames + 1);
          poses[o + 2]! += dz * (k - frames + 1);
          quatFromAxisAngle(0, 1, 0, (turn * (k - frames + 1)) / frames, q, 0);
          quatMul(q, 0, poses, o + POSE_ROOT_ROT, poses, o + POSE_ROOT_ROT);
        }
        const input = poses.slice();
        const res = lockFeet(HUMANOID, poses, frames, { fps: clip.fps });
        locked += res.lockedFrames[0] + res.lockedFrames[1];
        expect(Number.isFinite(res.maxCorrection) && Number.isFinite(res.maxShortfall)).toBe(true);
        expectUnitQuats(poses, frames);
        const legs = new Set([...legFloats('right'), ...legFloats('left')]);
        for (let k = 0; k < frames; k++) {
          for (let i = 0; i < POSE_STRIDE; i++) {
            if ((k === frames - 1 || !legs.has(i)) && poses[k * POSE_STRIDE + i] !== input[k * POSE_STRIDE + i]) changed++;
          }
        }
      }
    }
    expect(changed).toBe(0);
    expect(locked).toBeGreaterThan(500);
  });

  test('holdFromStart: a foot that stood at frame 0 stays there while the root drags it fast, until it lifts', () => {
    const frames = 24;
    // The stance dragged at 0.9 m/s (60 fps) for 12 frames, then lifted 2 cm a frame.
    const poses = new Float32Array(frames * POSE_STRIDE);
    for (let k = 0; k < frames; k++) {
      poses.set(poseOf(walk, 0), k * POSE_STRIDE);
      poses[k * POSE_STRIDE]! += 0.015 * Math.min(k, 12);
      poses[k * POSE_STRIDE + 1]! += 0.02 * Math.max(0, k - 12);
    }
    const plain = poses.slice(), input = poses.slice();
    lockFeet(HUMANOID, plain, frames, { fps: 60, keepFirstFrame: true });
    const res = lockFeet(HUMANOID, poses, frames, { fps: 60, keepFirstFrame: true, holdFromStart: true });
    const b = fk(poses, frames), bp = fk(plain, frames);
    for (const leg of LEGS) {
      const foot = LEG_PARTS[leg].foot;
      const a0 = at(b, foot, 0);
      let held = 0, dragged = 0;
      for (let k = 1; k < frames; k++) {
        if (!(bodyLowestY(HUMANOID, b, k * BODY_FRAME_STRIDE, foot) < 0.03)) break;
        held = Math.max(held, Math.hypot(at(b, foot, k)[0] - a0[0], at(b, foot, k)[2] - a0[2]));
        dragged = Math.max(dragged, Math.hypot(at(bp, foot, k)[0] - a0[0], at(bp, foot, k)[2] - a0[2]));
      }
      expect(dragged).toBeGreaterThan(0.1);
      expect(held).toBeLessThan(0.01);
    }
    expect(res.lockedFrames[0]).toBeGreaterThan(5);
    for (const k of [0, frames - 1]) expect(Array.from(poses.subarray(k * POSE_STRIDE, (k + 1) * POSE_STRIDE))).toEqual(Array.from(input.subarray(k * POSE_STRIDE, (k + 1) * POSE_STRIDE)));
    expectUnitQuats(poses, frames);
  });

  test('slideWith: a held foot slips as the physics under it slips, and only while that foot is down', () => {
    const frames = 24;
    // The stance dragged at 0.36 m/s for 12 frames, then lifted 2 cm a frame.
    const dragged = new Float32Array(frames * POSE_STRIDE);
    // The physics: the same stance slipping 4 mm a frame along -z for 8 frames, then standing
    // still, then (frames 10 on) lifted off the ground and moving on, which must not count.
    const physics = new Float32Array(frames * POSE_STRIDE);
    for (let k = 0; k < frames; k++) {
      dragged.set(poseOf(walk, 0), k * POSE_STRIDE);
      dragged[k * POSE_STRIDE]! += 0.006 * Math.min(k, 12);
      dragged[k * POSE_STRIDE + 1]! += 0.02 * Math.max(0, k - 12);
      physics.set(poseOf(walk, 0), k * POSE_STRIDE);
      physics[k * POSE_STRIDE + 2]! -= 0.004 * Math.min(k, 8) + 0.01 * Math.max(0, k - 10);
      physics[k * POSE_STRIDE + 1]! += 0.05 * (k >= 10 ? 1 : 0);
    }
    const held = dragged.slice(), slipping = dragged.slice();
    lockFeet(HUMANOID, held, frames, { fps: 60, keepFirstFrame: true, holdFromStart: true });
    lockFeet(HUMANOID, slipping, frames, { fps: 60, keepFirstFrame: true, holdFromStart: true, slideWith: physics });
    const bh = fk(held, frames), bs = fk(slipping, frames);
    for (const leg of LEGS) {
      const foot = LEG_PARTS[leg].foot;
      for (const k of [4, 8, 12]) {
        const h = at(bh, foot, k), s = at(bs, foot, k);
        // The slipping foot is where the held one is, moved by the physics' slide up to frame k.
        expect(s[0] - h[0]).toBeCloseTo(0, 2);
        expect(s[2] - h[2]).toBeCloseTo(-0.004 * Math.min(k, 8), 2);
      }
    }
    // With a physics whose feet stand still, the result is the held one, bit for bit.
    const still = new Float32Array(frames * POSE_STRIDE);
    for (let k = 0; k < frames; k++) still.set(poseOf(walk, 0), k * POSE_STRIDE);
    const again = dragged.slice();
    lockFeet(HUMANOID, again, frames, { fps: 60, keepFirstFrame: true, holdFromStart: true, slideWith: still });
    expect(Buffer.from(again.buffer).equals(Buffer.from(held.buffer))).toBe(true);
    expect(() => lockFeet(HUMANOID, dragged.slice(), frames, { fps: 60, slideWith: still.subarray(0, 5 * POSE_STRIDE) }))
      .toThrow(`Burst.Feet: lockFeet: slideWith holds ${5 * POSE_STRIDE} floats, need ${frames * POSE_STRIDE}`);
  });

  test('is deterministic', () => {
    const frames = walk.frameCount;
    const make = () => {
      const p = walk.poses.slice(0, frames * POSE_STRIDE);
      for (let k = 0; k < frames; k++) p[k * POSE_STRIDE + 2]! -= 0.008 * (k - frames + 1);
      return p;
    };
    const a = make(), b = make();
    const ra = lockFeet(HUMANOID, a, frames, { fps: walk.fps });
    lockFeet(HUMANOID, make(), 7, { fps: walk.fps }); // something else in between, through the same scratch
    const rb = lockFeet(HUMANOID, b, frames, { fps: walk.fps });
    expect(rb).toEqual(ra);
    expect(Buffer.from(b.buffer).equals(Buffer.from(a.buffer))).toBe(true);
    expect(a.some((v, i) => v !== make()[i])).toBe(true);
  });
});

describe('stepFeet', () => {
  /** Height of the foot's sole above the ground at frame k, metres. */
  const sole = (bodies: Float64Array, foot: number, k: number) => bodyLowestY(HUMANOID, bodies, k * BODY_FRAME_STRIDE, foot);
  /** How far the foot's contact point slides over the steps between frames whose soles are both under `below`, metres. */
  const slidOnGround = (bodies: Float64Array, foot: number, frames: number, below = 0.05) => {
    let slid = 0;
    for (let k = 1; k < frames; k++) if (sole(bodies, foot, k - 1) < below && sole(bodies, foot, k) < below) slid += contactSlide(bodies, foot, k);
    return slid;
  };

  test('a stance that the root drags along steps instead: each foot still while down, one foot in the air at a time, the ends exact', () => {
    const frames = 19;
    // Both feet down at both ends, 27 cm apart: the blend could only slide them.
    const poses = slidingRun(poseOf(walk, 0), frames, [0.015, 0, 0]);
    const input = poses.slice();
    const b0 = fk(poses, frames);
    expect(stepFeet(HUMANOID, poses, frames)).toBe(2);
    const b = fk(poses, frames);
    const airborne: number[][] = [];
    for (const leg of LEGS) {
      const foot = LEG_PARTS[leg].foot;
      const air: number[] = [];
      let slid = 0, dragged = 0;
      for (let k = 1; k < frames; k++) {
        // Down (both frames under the audit's low height): the contact point barely moves (a
        // straight leg falls a few millimetres short of its anchor as the root moves on).
        if (sole(b, foot, k - 1) < 0.05 && sole(b, foot, k) < 0.05) slid += contactSlide(b, foot, k);
        if (sole(b0, foot, k - 1) < 0.05 && sole(b0, foot, k) < 0.05) dragged += contactSlide(b0, foot, k);
        if (sole(b, foot, k) > 0.05) air.push(k);
      }
      expect(dragged).toBeGreaterThan(0.25);
      expect(slid).toBeLessThan(0.01);
      expect(air.length).toBeGreaterThan(2);
      airborne.push(air);
    }
    expect(airborne[0]!.filter((k) => airborne[1]!.includes(k))).toEqual([]);
    for (const k of [0, frames - 1]) expect(Array.from(poses.subarray(k * POSE_STRIDE, (k + 1) * POSE_STRIDE))).toEqual(Array.from(input.subarray(k * POSE_STRIDE, (k + 1) * POSE_STRIDE)));
    const legs = new Set([...legFloats('right'), ...legFloats('left')]);
    for (let k = 0; k < frames; k++) for (let i = 0; i < POSE_STRIDE; i++) if (!legs.has(i)) expect(poses[k * POSE_STRIDE + i]).toBe(input[k * POSE_STRIDE + i]);
    expectUnitQuats(poses, frames);
  });

  test('a foot dragged along the ground that lifts only after the drag, even as high as a step, still steps', () => {
    const frames = 19;
    // Still for 3 frames (simulation 2's, the blend holding), dragged 24 cm, then lifted 12 cm over
    // frames 12 to 15 (the blend lifting a foot it has already slid, as high as a walk's swing): a
    // slide with a hop, not a step.
    const poses = slidingRun(poseOf(walk, 0), frames, [0.015, 0, 0]);
    for (let k = 1; k < 3; k++) poses.copyWithin(k * POSE_STRIDE, 0, POSE_STRIDE);
    for (let k = 12; k <= 15; k++) poses[k * POSE_STRIDE + 1]! += 0.12;
    const b0 = fk(poses, frames);
    for (const leg of LEGS) {
      let high = 0;
      for (let k = 1; k < frames - 1; k++) high = Math.max(high, sole(b0, LEG_PARTS[leg].foot, k));
      expect(high).toBeGreaterThan(0.1);
    }
    expect(stepFeet(HUMANOID, poses, frames)).toBe(2);
    const b = fk(poses, frames);
    // (the hop stretches the standing leg past its reach for a few frames: a centimetre or two)
    for (const leg of LEGS) expect(slidOnGround(b, LEG_PARTS[leg].foot, frames)).toBeLessThan(0.03);
  });

  test('a foot dragged fast along the ground from the first frame, lifted only after the drag, still steps', () => {
    const frames = 19;
    // Dragged at 0.9 m/s from frame 0 (no still frame, so footSkate never counts it as planted: its
    // interval starts only under PLANTED_SPEED), 16 cm across the floor, then lifted 12 cm over
    // frames 12 to 15: a spin kick's blend dragged a walker's foot 40 cm in 5 frames this way.
    const poses = slidingRun(poseOf(walk, 0), frames, [0.015, 0, 0]);
    for (let k = 12; k <= 15; k++) poses[k * POSE_STRIDE + 1]! += 0.12;
    const b0 = fk(poses, frames);
    for (const leg of LEGS) {
      const foot = LEG_PARTS[leg].foot;
      expect(slidOnGround(b0, foot, frames, 0.04)).toBeGreaterThan(0.15);
      expect(footSkate(HUMANOID, Float32Array.from(b0), 0, frames - 1, 60, [foot])).toBeLessThan(0.04);
    }
    expect(stepFeet(HUMANOID, poses, frames)).toBe(2);
    const b = fk(poses, frames);
    for (const leg of LEGS) expect(slidOnGround(b, LEG_PARTS[leg].foot, frames)).toBeLessThan(0.03);
  });

  test('a foot dragged along the ground that ends in the air (the found clip\'s next step) steps there through the air', () => {
    const frames = 19, K = frames - 1;
    const poses = slidingRun(poseOf(walk, 0), frames, [0.015, 0, 0]);
    for (let k = 1; k < 3; k++) poses.copyWithin(k * POSE_STRIDE, 0, POSE_STRIDE);
    const foot = LEG_PARTS.right.foot;
    const b0 = fk(poses, frames);
    for (let k = K - 3; k <= K; k++) {
      const [x, y, z] = at(b0, foot, k);
      twoBoneIk(HUMANOID, poses, k * POSE_STRIDE, 'right', new Float64Array([x, y + 0.02 * (k - K + 4), z]));
    }
    const input = poses.slice();
    expect(sole(fk(poses, frames), foot, K)).toBeGreaterThan(0.06);
    expect(stepFeet(HUMANOID, poses, frames)).toBeGreaterThan(0);
    const b = fk(poses, frames);
    let slid = 0;
    for (let k = 1; k < frames; k++) if (sole(b, foot, k - 1) < 0.05 && sole(b, foot, k) < 0.05) slid += contactSlide(b, foot, k);
    expect(slid).toBeLessThan(0.03);
    expect(Array.from(poses.subarray(K * POSE_STRIDE))).toEqual(Array.from(input.subarray(K * POSE_STRIDE)));
  });

  /** A dragged stance whose right foot the blend has in the air over `up` (frame indices): 12 cm up, by IK. */
  const swingingRight = (frames: number, up: (k: number) => boolean) => {
    const poses = slidingRun(poseOf(walk, 0), frames, [0.015, 0, 0]);
    const b = fk(poses, frames);
    const foot = LEG_PARTS.right.foot;
    for (let k = 0; k < frames; k++) {
      if (!up(k)) continue;
      const [x, y, z] = at(b, foot, k);
      twoBoneIk(HUMANOID, poses, k * POSE_STRIDE, 'right', new Float64Array([x, y + 0.12, z]));
    }
    return poses;
  };

  test.each([
    ['down at frame 0', (k: number, K: number) => k > 0 && k < K],
    ['in the air at frame 0', (k: number, K: number) => k < K],
    ['in the air at both ends', () => true],
  ])('a foot steps only while the other supports the body: the other foot %s', (_, up) => {
    const frames = 19, K = frames - 1;
    const poses = swingingRight(frames, (k) => up(k, K));
    const b0 = fk(poses, frames);
    const left = LEG_PARTS.left.foot, right = LEG_PARTS.right.foot;
    // Before: the left foot slides along the ground while the right one is in the air.
    let dragged = 0;
    for (let k = 1; k < frames; k++) if (sole(b0, left, k - 1) < 0.05 && sole(b0, left, k) < 0.05) dragged += contactSlide(b0, left, k);
    expect(dragged).toBeGreaterThan(0.2);
    expect(stepFeet(HUMANOID, poses, frames)).toBeGreaterThan(1);
    const b = fk(poses, frames);
    let slid = 0, lifted = 0;
    for (let k = 1; k < frames; k++) {
      // Always a foot on the ground (a leg stretched toward a held foot falls a few millimetres short).
      expect(Math.min(sole(b, left, k), sole(b, right, k))).toBeLessThan(SUPPORT_HEIGHT + 0.005);
      if (sole(b, left, k - 1) < 0.05 && sole(b, left, k) < 0.05) slid += contactSlide(b, left, k);
      lifted = Math.max(lifted, sole(b, left, k));
    }
    expect(slid).toBeLessThan(0.03);
    expect(lifted).toBeGreaterThan(0.05);
    expectUnitQuats(poses, frames);
  });

  test('a foot that lands where the last frame holds it a little above the ground stands on the ground until the end', () => {
    const frames = 19, K = frames - 1;
    // Both feet dragged 27 cm, and the last frame (the found clip's) 3.3 cm up: its soles hover there.
    const poses = slidingRun(poseOf(walk, 0), frames, [0.015, 0, 0]);
    const left = LEG_PARTS.left.foot, right = LEG_PARTS.right.foot;
    // (the walk's frame 0 has one sole 1.8 cm above the other: set it level first)
    const level = fk(poses, frames);
    const [high, leg] = sole(level, left, 0) > sole(level, right, 0) ? [left, 'left' as const] : [right, 'right' as const];
    const dy = Math.abs(sole(level, left, 0) - sole(level, right, 0));
    for (let k = 0; k < frames; k++) {
      const [x, y, z] = at(level, high, k);
      twoBoneIk(HUMANOID, poses, k * POSE_STRIDE, leg, new Float64Array([x, y - dy, z]));
    }
    poses[K * POSE_STRIDE + 1]! += 0.033;
    const b0 = fk(poses, frames);
    for (const f of [left, right]) {
      expect(sole(b0, f, K)).toBeGreaterThan(SUPPORT_HEIGHT);
      expect(sole(b0, f, K)).toBeLessThan(0.04);
    }
    expect(stepFeet(HUMANOID, poses, frames)).toBe(2);
    const b = fk(poses, frames);
    for (let k = 1; k < K; k++) expect(Math.min(sole(b, left, k), sole(b, right, k))).toBeLessThan(SUPPORT_HEIGHT);
    // ... and rises to the last frame's height over the settling frames, not in one.
    for (const f of [left, right]) for (let k = K - SETTLE_FRAMES + 1; k <= K; k++) expect(Math.abs(sole(b, f, k) - sole(b, f, k - 1))).toBeLessThan(0.033 / 2);
  });

  test('leaves alone feet that stand still, and a foot that steps already', () => {
    const frames = 19;
    const still = slidingRun(poseOf(walk, 0), frames, [0, 0, 0]);
    const a = still.slice();
    expect(stepFeet(HUMANOID, a, frames)).toBe(0);
    expect(Array.from(a)).toEqual(Array.from(still));
    // The walk's own frames: its feet travel while off the ground, none is dragged.
    const w = walk.poses.slice(0, frames * POSE_STRIDE);
    const before = w.slice();
    const b0 = fk(w, frames);
    const n = stepFeet(HUMANOID, w, frames);
    for (const leg of LEGS) {
      const foot = LEG_PARTS[leg].foot;
      let high = 0;
      for (let k = 1; k < frames - 1; k++) high = Math.max(high, sole(b0, foot, k));
      if (high > 0.05) for (const i of legFloats(leg)) for (let k = 0; k < frames; k++) expect(w[k * POSE_STRIDE + i]).toBe(before[k * POSE_STRIDE + i]);
    }
    expect(n).toBeLessThanOrEqual(1);
  });
});

describe('liftSwingFeet', () => {
  const sole = (bodies: Float64Array, foot: number, k: number) => bodyLowestY(HUMANOID, bodies, k * BODY_FRAME_STRIDE, foot);

  test('a foot the simulation keeps down is lifted only as far as the blend has gone toward the clip\'s swing', () => {
    // The simulation: the walk's first frame held (both feet down). The clip: the walk's frame with
    // the right foot highest in its swing, held. The blend's weight rises linearly over 21 frames.
    const frames = 21;
    const foot = LEG_PARTS.right.foot;
    const wb = fk(walk.poses, walk.frameCount);
    let high = 0;
    for (let k = 1; k < walk.frameCount; k++) if (sole(wb, foot, k) > sole(wb, foot, high)) high = k;
    const swing = sole(wb, foot, high);
    expect(swing).toBeGreaterThan(SWING_HEIGHT + 0.03);
    const sim = new Float32Array(frames * POSE_STRIDE), clip = new Float32Array(frames * POSE_STRIDE);
    for (let k = 0; k < frames; k++) {
      sim.set(poseOf(walk, 0), k * POSE_STRIDE);
      clip.set(poseOf(walk, high), k * POSE_STRIDE);
      // the clip over the simulation's root, so only the leg differs
      for (let i = 0; i < 3; i++) clip[k * POSE_STRIDE + i] = sim[k * POSE_STRIDE + i]!;
    }
    const weight = (k: number) => k / (frames - 1);
    const poses = sim.slice();
    const down = sole(fk(sim), foot, 0);
    expect(down).toBeLessThan(0.02);
    liftSwingFeet(HUMANOID, poses, clip, frames, sim, weight);
    const b = fk(poses, frames);
    const cb = fk(clip, frames);
    for (let k = 1; k < frames - 1; k++) {
      const want = (1 - weight(k)) * down + weight(k) * sole(cb, foot, k);
      // never above where the blend takes it, and up to it once the rate limit lets the lift rise
      expect(sole(b, foot, k)).toBeLessThan(Math.max(want, down) + 2 * MM);
      if (k >= 4 && k <= frames - 5) expect(sole(b, foot, k)).toBeGreaterThan(Math.min(want, SWING_LIFT_RATE * (frames - 1 - k) + down) - 5 * MM);
    }
    // at the start the simulation's foot stays on the ground (it was lifted to the clip's whole swing at the rate limit)
    expect(sole(b, foot, 1)).toBeLessThan(down + 0.01);
    expect(sole(b, foot, 2)).toBeLessThan(down + 0.015);
    // the other foot and the ends are untouched
    expect(Array.from(poses.subarray(0, POSE_STRIDE))).toEqual(Array.from(sim.subarray(0, POSE_STRIDE)));
    for (let k = 0; k < frames; k++) for (const i of legFloats('left')) expect(poses[k * POSE_STRIDE + i]).toBe(sim[k * POSE_STRIDE + i]);
  });
});

/** The walk's first frame held (simulation 2 standing), and the same with the whole body raised by `up(k)` and drifting `drift` a frame (a hop the blend made). */
function hop(frames: number, up: (k: number) => number, drift = 0): { sim: Float32Array; poses: Float32Array } {
  const sim = slidingRun(poseOf(walk, 0), frames, [0, 0, 0]);
  const poses = sim.slice();
  for (let k = 0; k < frames; k++) {
    poses[k * POSE_STRIDE + 1]! += up(k);
    poses[k * POSE_STRIDE]! += drift * k;
  }
  return { sim, poses };
}

describe('standOnGround', () => {
  const sole = (bodies: Float64Array, foot: number, k: number) => bodyLowestY(HUMANOID, bodies, k * BODY_FRAME_STRIDE, foot);
  const lowest = (bodies: Float64Array, k: number) => Math.min(sole(bodies, LEG_PARTS.left.foot, k), sole(bodies, LEG_PARTS.right.foot, k));

  test('a body the blend lifts off the floor where simulation 2 stands comes down onto a foot, the ends exact', () => {
    const frames = 19, K = frames - 1;
    // 8 cm up over the middle frames, easing in and out over 4 frames.
    const up = (k: number) => 0.08 * Math.min(1, k / 4, (K - k) / 4);
    const { sim, poses } = hop(frames, up);
    const input = poses.slice();
    const b0 = fk(poses, frames);
    expect(Math.max(...Array.from({ length: K - 1 }, (_, i) => lowest(b0, i + 1)))).toBeGreaterThan(0.07);
    expect(standOnGround(HUMANOID, poses, frames, sim)).toBeGreaterThan(0.05);
    const b = fk(poses, frames);
    for (let k = 1; k < K; k++) expect(lowest(b, k)).toBeLessThan(SUPPORT_HEIGHT + 0.005);
    for (const k of [0, K]) expect(Array.from(poses.subarray(k * POSE_STRIDE, (k + 1) * POSE_STRIDE))).toEqual(Array.from(input.subarray(k * POSE_STRIDE, (k + 1) * POSE_STRIDE)));
    // No body below the floor either.
    for (let k = 0; k < frames; k++) expect(lowest(b, k)).toBeGreaterThan(-0.005);
    expectUnitQuats(poses, frames);
  });

  test('leaves alone a hop over a body that is in the air in simulation 2 too, and feet that sweep through', () => {
    const frames = 19, K = frames - 1;
    const up = (k: number) => 0.08 * Math.min(1, k / 4, (K - k) / 4);
    // Simulation 2 in the air as well: nothing to stand on.
    const a = hop(frames, up);
    for (let k = 0; k < frames; k++) a.sim[k * POSE_STRIDE + 1]! += 0.1;
    const before = a.poses.slice();
    expect(standOnGround(HUMANOID, a.poses, frames, a.sim)).toBe(0);
    expect(Array.from(a.poses)).toEqual(Array.from(before));
    // The feet moving 2 cm a frame while up: they stay in the air rather than skate.
    const b = hop(frames, up, 0.02);
    const beforeB = b.poses.slice();
    expect(standOnGround(HUMANOID, b.poses, frames, b.sim)).toBe(0);
    expect(Array.from(b.poses)).toEqual(Array.from(beforeB));
  });
});

describe('settleOnGround', () => {
  const lowestOf = (poses: Float32Array, frames: number) => {
    const b = fk(poses, frames);
    return Array.from({ length: frames }, (_, k) => frameLowestY(HUMANOID, b, k * BODY_FRAME_STRIDE));
  };
  const drops = (before: Float32Array, after: Float32Array, frames: number) => Array.from({ length: frames }, (_, k) => before[k * POSE_STRIDE + 1]! - after[k * POSE_STRIDE + 1]!);

  test('brings a body that sweeps through the air where simulation 2 stands down onto the floor, by a smooth drop, the ends exact', () => {
    const frames = 25, K = frames - 1;
    const up = (k: number) => 0.08 * Math.min(1, k / 4, (K - k) / 4);
    // Feet moving 2 cm a frame: standOnGround leaves them in the air; the whole body comes down.
    const { sim, poses } = hop(frames, up, 0.02);
    const input = poses.slice();
    // Down to simulation 2's lowest point, or to the floor where that is below it.
    const low0 = Math.max(0, lowestOf(sim, frames)[0]!);
    expect(Math.max(...lowestOf(poses, frames))).toBeGreaterThan(low0 + 0.07);
    expect(Math.max(...settleOnGround(HUMANOID, poses, frames, sim))).toBeGreaterThan(0.07);
    const low = lowestOf(poses, frames);
    // Where the drop's rate lets it (3 frames of SWING_LIFT_RATE cover the 8 cm), the body stands as simulation 2 does.
    for (let k = 4; k <= K - 4; k++) expect(Math.abs(low[k]! - low0)).toBeLessThan(MM);
    // No lower than the floor (the ends are simulation 2's frames and the clip's, as they were).
    for (let k = 1; k < K; k++) expect(low[k]!).toBeGreaterThan(-MM);
    const d = drops(input, poses, frames);
    for (let k = 1; k < frames; k++) expect(Math.abs(d[k]! - d[k - 1]!)).toBeLessThanOrEqual(SWING_LIFT_RATE + 1e-6);
    // Only the root's height moves.
    for (let k = 0; k < frames; k++) {
      for (let i = 0; i < POSE_STRIDE; i++) if (i !== 1) expect(poses[k * POSE_STRIDE + i]).toBe(input[k * POSE_STRIDE + i]);
    }
    for (const k of [0, K]) expect(d[k]).toBe(0);
  });

  test('never drops a frame below the floor, even beside frames that hang higher, and leaves a body in the air in simulation 2 too', () => {
    const frames = 25, K = frames - 1;
    // 8 cm up, but one frame in the middle only 1 cm up: the drop must pass under it.
    const up = (k: number) => (k === 12 ? 0.01 : 0.08 * Math.min(1, k / 4, (K - k) / 4));
    const { sim, poses } = hop(frames, up);
    const input = poses.slice();
    settleOnGround(HUMANOID, poses, frames, sim);
    const low = lowestOf(poses, frames), low0 = Math.max(0, lowestOf(sim, frames)[0]!);
    const d = drops(input, poses, frames);
    expect(low[12]! - low0).toBeGreaterThan(-MM);
    expect(d[12]!).toBeLessThan(0.01 + MM);
    for (let k = 1; k < frames; k++) expect(Math.abs(d[k]! - d[k - 1]!)).toBeLessThanOrEqual(SWING_LIFT_RATE + 1e-6);
    // Far from frame 12 the body still comes down.
    expect(low[5]! - low0).toBeLessThan(MM);

    const a = hop(frames, up);
    for (let k = 0; k < frames; k++) a.sim[k * POSE_STRIDE + 1]! += 0.1;
    const before = a.poses.slice();
    expect(Math.max(...settleOnGround(HUMANOID, a.poses, frames, a.sim))).toBe(0);
    expect(Array.from(a.poses)).toEqual(Array.from(before));
  });
});

describe('lockFeet with plants found in other poses', () => {
  const sole = (bodies: Float64Array, foot: number, k: number) => bodyLowestY(HUMANOID, bodies, k * BODY_FRAME_STRIDE, foot);
  test('holds a foot at the found plant only where the leg reaches it: a body far from it keeps its feet on the floor', () => {
    // The blend slides the standing body 1.2 m over 25 frames; the found clip stands still where
    // the body ends, its feet planted there from the first frame.
    const frames = 25, K = frames - 1;
    const poses = slidingRun(poseOf(walk, 0), frames, [0.05, 0, 0]);
    const clip = slidingRun(poseOf(walk, 0), frames, [0, 0, 0]);
    const base = frameLowestY(HUMANOID, fk(poses, 1), 0);
    for (const p of [poses, clip]) for (let k = 0; k < frames; k++) p[k * POSE_STRIDE + 1]! -= base;
    const input = poses.slice();
    lockFeet(HUMANOID, poses, frames, { fps: 60, keepFirstFrame: true, detectFrom: clip });
    const b = fk(poses, frames), b0 = fk(input, frames), c = fk(clip, frames);
    for (const leg of LEGS) {
      const foot = LEG_PARTS[leg].foot;
      for (let k = 0; k < frames; k++) {
        // Never lifted off the floor reaching for an anchor a metre away (by no more than the
        // shortfall a held frame may have).
        expect(sole(b, foot, k), `${leg} foot, frame ${k}`).toBeLessThan(sole(b0, foot, k) + DETECT_REACH + 0.005);
      }
      // Near the end, where the leg reaches, the foot stands on the clip's plant.
      const [x, , z] = at(b, foot, K - 1), [cx, , cz] = at(c, foot, K - 1);
      expect(Math.hypot(x - cx, z - cz), `${leg} foot at the plant`).toBeLessThan(0.03);
    }
  });
});

describe('settleOnGround, twice', () => {
  test('a second call given the first one\'s drop keeps the two drops together within the rate', () => {
    const frames = 25, K = frames - 1;
    const up = (k: number) => 0.08 * Math.min(1, k / 4, (K - k) / 4);
    const { sim, poses } = hop(frames, up, 0.02);
    const input = poses.slice();
    const first = settleOnGround(HUMANOID, poses, frames, sim);
    // A later stage lifts the body again by as much (a step's leg that cannot reach).
    for (let k = 0; k < frames; k++) poses[k * POSE_STRIDE + 1]! += up(k);
    const lifted = poses.slice();
    const total = settleOnGround(HUMANOID, poses, frames, sim, first);
    const drop = Array.from({ length: frames }, (_, k) => input[k * POSE_STRIDE + 1]! + up(k) - poses[k * POSE_STRIDE + 1]!);
    for (let k = 0; k < frames; k++) expect(drop[k]!).toBeCloseTo(total[k]!, 5);
    for (let k = 1; k < frames; k++) expect(Math.abs(drop[k]! - drop[k - 1]!)).toBeLessThanOrEqual(SWING_LIFT_RATE + 1e-6);
    // Without the first drop, the second call would drop at the full rate again on top of it.
    const again = lifted.slice();
    const alone = settleOnGround(HUMANOID, again, frames, sim);
    expect(Math.max(...Array.from({ length: K }, (_, k) => Math.abs(first[k + 1]! + alone[k + 1]! - first[k]! - alone[k]!)))).toBeGreaterThan(SWING_LIFT_RATE * 1.5);
  });
});

describe('keepAboveGround', () => {
  test('lifts a frame that sinks out of the ground, and its neighbours on their feet no higher than LIFT_HOVER', () => {
    const frames = 30;
    const poses = slidingRun(poseOf(walk, 0), frames, [0, 0, 0]);
    const b0 = fk(poses, 1);
    // Standing on the floor: the walk's first frame lowered onto it.
    const base = frameLowestY(HUMANOID, b0, 0);
    for (let k = 0; k < frames; k++) poses[k * POSE_STRIDE + 1]! -= base;
    // Frames 14-15 dip 4 cm into the ground.
    poses[14 * POSE_STRIDE + 1]! -= 0.04;
    poses[15 * POSE_STRIDE + 1]! -= 0.04;
    const input = poses.slice();
    keepAboveGround(HUMANOID, poses);
    const b = fk(poses, frames);
    const low = Array.from({ length: frames }, (_, k) => frameLowestY(HUMANOID, b, k * BODY_FRAME_STRIDE));
    for (let k = 0; k < frames; k++) {
      expect(low[k]!).toBeGreaterThan(-MM);
      expect(low[k]!).toBeLessThan(LIFT_HOVER + MM);
    }
    // The neighbours rise toward the dip (the lift is spread), and frames beyond the tent are untouched.
    expect(poses[13 * POSE_STRIDE + 1]!).toBeGreaterThan(input[13 * POSE_STRIDE + 1]! + 0.02);
    expect(poses[3 * POSE_STRIDE + 1]).toBe(input[3 * POSE_STRIDE + 1]);
  });
});
