/**
 * The quality figures of a response (measureResponseQuality) on synthetic tracks of the rest pose,
 * each with one thing wrong by a known amount. Expected values come from the body definition's
 * numbers by hand, not from the functions under test.
 */
import { describe, expect, test } from 'vitest';
import { BODY_FRAME_STRIDE, BODY_STRIDE, JOINT_COUNT, JOINT_NAMES, POSE_JOINT_ROT, POSE_ROOT_ROT, POSE_STRIDE } from '../../src/core/character/layout.ts';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import { quatFromAxisAngle } from '../../src/core/motion/quat.ts';
import { footSkate, measureResponseQuality, type QualityInput } from '../../src/core/response/quality.ts';
import { computeBodyTransforms } from '../../src/core/motion/fk.ts';

const FPS = 60;
const EPS = 1e-4;
const LEFT_FOOT = 15, RIGHT_ELBOW = JOINT_NAMES.indexOf('rightElbow');

/** Root height at which the rest pose stands with its soles on y = 0: the leg's joint offsets and the foot box, by hand. */
function standingHeight(): number {
  let y = 0;
  for (let b = LEFT_FOOT; b > 0; b = HUMANOID.bodies[b]!.parent) y += HUMANOID.bodies[b]!.jointOffset[1];
  const foot = HUMANOID.bodies[LEFT_FOOT]!.shape;
  if (foot.kind !== 'box') throw new Error('test: expected a box foot');
  return -(y + foot.center[1] - foot.halfExtents[1]);
}
const STAND = standingHeight();

/** `frames` frames of the rest pose standing at (x, STAND + lift, z). */
function restTrack(frames: number, x = 0, z = 0, lift = 0): Float32Array {
  const p = new Float32Array(frames * POSE_STRIDE);
  for (let k = 0; k < frames; k++) {
    const o = k * POSE_STRIDE;
    p[o] = x; p[o + 1] = STAND + lift; p[o + 2] = z;
    p[o + POSE_ROOT_ROT + 3] = 1;
    for (let j = 0; j < JOINT_COUNT; j++) p[o + POSE_JOINT_ROT + 4 * j + 3] = 1;
  }
  return p;
}

/** An attacker far away (5 m along x), standing: touches neither the recipient nor the ground. */
const farAttacker = (frames: number) => restTrack(frames, 5, 0, 0.01);

function input(recipientPoses: Float32Array, t0: number, t1: number, extra: Partial<QualityInput> = {}): QualityInput {
  const n = recipientPoses.length / POSE_STRIDE;
  return { recipientPoses, attackerPoses: farAttacker(n), fps: FPS, t0, t1, delay: 0.15, ...extra };
}

function setJoint(p: Float32Array, frame: number, joint: number, ax: number, ay: number, az: number, angle: number): void {
  quatFromAxisAngle(ax, ay, az, angle, p, frame * POSE_STRIDE + POSE_JOINT_ROT + 4 * joint);
}

describe('a clean track', () => {
  test('reads zero everywhere: standing still, on the ground, nothing touching', () => {
    const q = measureResponseQuality(HUMANOID, input(restTrack(30), 10, 20));
    expect(q.groundPenetrationCm).toBeLessThan(EPS);
    expect(q.characterPenetrationCm).toBe(0);
    expect(q.peakJointSpeed).toBeLessThan(EPS);
    expect(q.peakRootSpeed).toBeLessThan(EPS);
    expect(q.footSkateCm).toBeLessThan(EPS);
    expect(q.spliceIn).toEqual({ poseDeg: expect.closeTo(0, 3), rootVelocityJump: expect.closeTo(0, 3), jointSpeedJump: expect.closeTo(0, 3) });
    expect(q.fell).toBe(false);
    expect(q.activeTime).toBeCloseTo(10 / FPS - 0.15, 9);
  });
});

describe('ground penetration', () => {
  test('a recipient pushed 5 cm into the ground reads 5 cm, in any frame of the result', () => {
    const p = restTrack(30);
    p[3 * POSE_STRIDE + 1]! -= 0.05; // a Before frame, well ahead of the transition
    expect(measureResponseQuality(HUMANOID, input(p, 10, 20)).groundPenetrationCm).toBeCloseTo(5, 3);
  });

  test('the attacker counts too', () => {
    const p = restTrack(30);
    const a = restTrack(30, 5, 0, -0.05);
    expect(measureResponseQuality(HUMANOID, input(p, 10, 20, { attackerPoses: a })).groundPenetrationCm).toBeCloseTo(5, 3);
  });

  test('kneeling with the shins 3 cm into the floor reads 3 cm: every body counts, not only the feet', () => {
    // Thighs hanging straight down, knees bent 90 degrees so the shins lie along -z at knee height,
    // ankles turned 90 more so the toes point up, clear of the floor. The lowest points are then
    // the shin capsules' undersides, one radius below the knee pivots.
    const p = restTrack(30);
    const shin = HUMANOID.bodies[14]!;
    if (shin.shape.kind !== 'capsule') throw new Error('test: expected a capsule shin');
    const kneeY = shin.jointOffset[1] + HUMANOID.bodies[13]!.jointOffset[1]; // below the root
    for (let k = 0; k < 30; k++) {
      for (const name of ['leftKnee', 'rightKnee', 'leftAnkle', 'rightAnkle'] as const) setJoint(p, k, JOINT_NAMES.indexOf(name), 1, 0, 0, Math.PI / 2);
      p[k * POSE_STRIDE + 1] = -kneeY + shin.shape.radius - 0.03;
    }
    expect(measureResponseQuality(HUMANOID, input(p, 10, 20)).groundPenetrationCm).toBeCloseTo(3, 3);
  });
});

describe('character penetration', () => {
  /**
   * The attacker upside down (turned 180 degrees about z) above the recipient, head to head: both
   * head capsules are vertical and collinear, so the overlap is the two radii minus the gap between
   * the segments' facing ends.
   */
  function headToHead(gap: number): { rp: Float32Array; ap: Float32Array; expected: number } {
    const frames = 20;
    const rp = restTrack(frames);
    const ap = restTrack(frames);
    const rb = new Float32Array(BODY_FRAME_STRIDE), ab = new Float32Array(BODY_FRAME_STRIDE);
    for (let k = 0; k < frames; k++) quatFromAxisAngle(0, 0, 1, Math.PI, ap, k * POSE_STRIDE + POSE_ROOT_ROT);
    computeBodyTransforms(HUMANOID, rp, 1, rb);
    computeBodyTransforms(HUMANOID, ap, 1, ab);
    const head = HUMANOID.bodies[3]!.shape;
    if (head.kind !== 'capsule' || head.axis !== 'y') throw new Error('test: expected a vertical head capsule');
    const HEAD = 3 * BODY_STRIDE;
    const topR = rb[HEAD + 1]! + head.center[1] + head.halfLength; // recipient's upper segment end
    // The inverted attacker's head segment end nearest the recipient, before moving it:
    const bottomA = ab[HEAD + 1]! - head.center[1] - head.halfLength;
    const dy = topR + gap - bottomA;
    // Turned about z, the head's centre keeps its z offset: the two segments are collinear once the head pivots line up.
    const dx = rb[HEAD]! - ab[HEAD]!, dz = rb[HEAD + 2]! - ab[HEAD + 2]!;
    for (let k = 0; k < frames; k++) {
      ap[k * POSE_STRIDE]! += dx;
      ap[k * POSE_STRIDE + 1]! += dy;
      ap[k * POSE_STRIDE + 2]! += dz;
    }
    return { rp, ap, expected: 2 * head.radius - gap };
  }

  test('two heads overlapping by 3 cm read 3 cm', () => {
    const { rp, ap, expected } = headToHead(0.15);
    expect(expected).toBeCloseTo(0.03, 9);
    const q = measureResponseQuality(HUMANOID, input(rp, 5, 10, { attackerPoses: ap }));
    expect(q.characterPenetrationCm).toBeCloseTo(3, 3);
  });

  test('two heads 1 cm apart read 0', () => {
    const { rp, ap } = headToHead(0.19);
    expect(measureResponseQuality(HUMANOID, input(rp, 5, 10, { attackerPoses: ap })).characterPenetrationCm).toBe(0);
  });

  test('an overlap in the found clip after the transition counts (the whole result)', () => {
    const { rp, ap } = headToHead(0.15);
    const far = farAttacker(20);
    far.set(ap.subarray(18 * POSE_STRIDE), 18 * POSE_STRIDE); // only the last two frames touch
    expect(measureResponseQuality(HUMANOID, input(rp, 5, 10, { attackerPoses: far })).characterPenetrationCm).toBeCloseTo(3, 3);
  });
});

describe('peak speeds inside the transition', () => {
  test('a joint flipping by 170 degrees in one 60 fps frame reads 178 rad/s', () => {
    const p = restTrack(30);
    for (let k = 15; k < 30; k++) setJoint(p, k, RIGHT_ELBOW, 1, 0, 0, (170 * Math.PI) / 180);
    const q = measureResponseQuality(HUMANOID, input(p, 10, 20));
    expect(q.peakJointSpeed).toBeCloseTo((170 * Math.PI / 180) * 60, 2);
    expect(q.peakJointSpeed).toBeCloseTo(178.02, 1);
  });

  test('the same flip before the transition, or after the frame past its end, is not counted', () => {
    const p = restTrack(30);
    for (let k = 5; k < 30; k++) setJoint(p, k, RIGHT_ELBOW, 1, 0, 0, 3);
    expect(measureResponseQuality(HUMANOID, input(p, 10, 20)).peakJointSpeed).toBeLessThan(EPS);
    const r = restTrack(30);
    for (let k = 22; k < 30; k++) setJoint(r, k, RIGHT_ELBOW, 1, 0, 0, 3);
    expect(measureResponseQuality(HUMANOID, input(r, 10, 20)).peakJointSpeed).toBeLessThan(EPS);
  });

  test('the step onto the found clip (t1 to t1 + 1) is inside', () => {
    const p = restTrack(30);
    for (let k = 21; k < 30; k++) setJoint(p, k, RIGHT_ELBOW, 0, 0, 1, 1);
    expect(measureResponseQuality(HUMANOID, input(p, 10, 20)).peakJointSpeed).toBeCloseTo(60, 3);
  });

  test('the root rotation counts like a joint, and a root jumping 10 cm in a frame reads 6 m/s', () => {
    const p = restTrack(30);
    for (let k = 12; k < 30; k++) {
      quatFromAxisAngle(0, 1, 0, 0.5, p, k * POSE_STRIDE + POSE_ROOT_ROT);
      p[k * POSE_STRIDE + 2]! += 0.1;
    }
    const q = measureResponseQuality(HUMANOID, input(p, 10, 20));
    expect(q.peakJointSpeed).toBeCloseTo(30, 3);
    expect(q.peakRootSpeed).toBeCloseTo(6, 3);
  });
});

describe('the seams, against the frames a viewer sees on either side', () => {
  test('a 30 degree jump at the splice-in and a velocity change at the splice-out', () => {
    const p = restTrack(40);
    // A joint turns 30 degrees between frames 9 and 10 (t0 = 10) and stays.
    for (let k = 10; k < 40; k++) setJoint(p, k, RIGHT_ELBOW, 1, 0, 0, Math.PI / 6);
    // The root moves at 1 m/s along x up to t1 = 25, then at 3 m/s.
    for (let k = 0; k < 40; k++) p[k * POSE_STRIDE] = k <= 25 ? k / FPS : 25 / FPS + (3 * (k - 25)) / FPS;
    const q = measureResponseQuality(HUMANOID, input(p, 10, 25));
    expect(q.spliceIn.poseDeg).toBeCloseTo(30, 3);
    // 30 degrees in one step from rest and back to rest: 0.524 rad * 60 = 31.4 rad/s each way.
    expect(q.spliceIn.jointSpeedJump).toBeCloseTo((Math.PI / 6) * 60, 2);
    expect(q.spliceIn.rootVelocityJump).toBeLessThan(EPS);
    expect(q.spliceOut.poseDeg).toBeLessThan(EPS);
    expect(q.spliceOut.rootVelocityJump).toBeCloseTo(2, 3);
    expect(q.spliceOut.jointSpeedJump).toBeLessThan(EPS);
  });

  test('a joint speeding up from 2 to 5 rad/s across a seam reads a 3 rad/s jump', () => {
    const p = restTrack(30);
    let angle = 0;
    for (let k = 0; k < 30; k++) {
      setJoint(p, k, RIGHT_ELBOW, 1, 0, 0, angle);
      angle += (k < 10 ? 2 : 5) / FPS; // the step 9 -> 10 is still slow, 10 -> 11 fast
    }
    const q = measureResponseQuality(HUMANOID, input(p, 10, 20));
    expect(q.spliceIn.jointSpeedJump).toBeCloseTo(3, 3);
  });

  test('with no frame on one side a seam reads null', () => {
    const p = restTrack(20);
    const q = measureResponseQuality(HUMANOID, input(p, 0, 19));
    expect(q.spliceIn).toEqual({ poseDeg: null, rootVelocityJump: null, jointSpeedJump: null });
    expect(q.spliceOut).toEqual({ poseDeg: null, rootVelocityJump: null, jointSpeedJump: null });
    // One frame past the splice-out: the pose step exists, the velocity jump only at t1 (it has both neighbours).
    const r = measureResponseQuality(HUMANOID, input(p, 1, 18));
    expect(r.spliceOut.poseDeg).toBeCloseTo(0, 6);
    expect(r.spliceOut.rootVelocityJump).toBeCloseTo(0, 6);
    expect(r.spliceIn.poseDeg).toBeCloseTo(0, 6);
  });
});

describe('foot skate', () => {
  test('feet planted on the floor, then sliding 10 cm over the transition, read 10 cm; a slide before it does not count', () => {
    const p = restTrack(40);
    // Frames 0-4 slide 8 cm, 5-10 stand still, then 10 cm over the 20 frames of the transition.
    for (let k = 0; k < 40; k++) p[k * POSE_STRIDE] = k < 5 ? 0.02 * k : k <= 10 ? 0.08 : 0.08 + (0.1 * Math.min(k - 10, 20)) / 20;
    const q = measureResponseQuality(HUMANOID, input(p, 10, 30));
    expect(q.footSkateCm).toBeCloseTo(10, 3);
  });

  test('a foot 3.5 cm up sliding slowly counts as planted; moving fast it is a step; 10 cm up it is lifted', () => {
    const slide = (lift: number, speed: number) => {
      const p = restTrack(40, 0, 0, lift);
      for (let k = 0; k < 40; k++) p[k * POSE_STRIDE + 2] = (speed * k) / FPS;
      return measureResponseQuality(HUMANOID, input(p, 10, 30)).footSkateCm;
    };
    expect(slide(0.035, 0.15)).toBeCloseTo(15 * 20 / FPS, 3);
    expect(slide(0.035, 1)).toBe(0);
    expect(slide(0.1, 0.15)).toBe(0);
  });

  test('a foot low but fast from the start has not landed (a captured heel coming down): no skate', () => {
    const p = restTrack(40, 0, 0, 0.01);
    for (let k = 0; k < 40; k++) p[k * POSE_STRIDE + 2] = (1.5 * k) / FPS;
    expect(measureResponseQuality(HUMANOID, input(p, 10, 30)).footSkateCm).toBe(0);
  });

  test('a foot rolling up onto its toes does not slide, though its ankle moves', () => {
    // The left ankle turns the toes down by up to 0.6 rad while the root is moved to keep the
    // foot's front lower corner where it was; the right leg is lifted out of the way.
    const frames = 30;
    const p = restTrack(frames);
    const foot = HUMANOID.bodies[LEFT_FOOT]!.shape;
    if (foot.kind !== 'box') throw new Error('test: expected a box foot');
    const toe = [foot.center[0] + foot.halfExtents[0], foot.center[1] - foot.halfExtents[1], foot.center[2] + foot.halfExtents[2]];
    const b = new Float32Array(BODY_FRAME_STRIDE);
    const toeAt = (k: number) => {
      computeBodyTransforms(HUMANOID, p.subarray(k * POSE_STRIDE, (k + 1) * POSE_STRIDE), 1, b);
      const t = LEFT_FOOT * BODY_STRIDE, out = [0, 0, 0];
      const qx = b[t + 3]!, qy = b[t + 4]!, qz = b[t + 5]!, qw = b[t + 6]!;
      const [vx, vy, vz] = toe as [number, number, number];
      out[0] = b[t]! + (1 - 2 * (qy * qy + qz * qz)) * vx + 2 * (qx * qy - qw * qz) * vy + 2 * (qx * qz + qw * qy) * vz;
      out[1] = b[t + 1]! + 2 * (qx * qy + qw * qz) * vx + (1 - 2 * (qx * qx + qz * qz)) * vy + 2 * (qy * qz - qw * qx) * vz;
      out[2] = b[t + 2]! + 2 * (qx * qz - qw * qy) * vx + 2 * (qy * qz + qw * qx) * vy + (1 - 2 * (qx * qx + qy * qy)) * vz;
      return { toe: out, ankle: [b[t]!, b[t + 2]!] };
    };
    const start = toeAt(0);
    for (let k = 0; k < frames; k++) {
      setJoint(p, k, JOINT_NAMES.indexOf('rightHip'), 1, 0, 0, -1);
      setJoint(p, k, JOINT_NAMES.indexOf('leftAnkle'), 1, 0, 0, (0.6 * k) / (frames - 1));
      const now = toeAt(k);
      for (let a = 0; a < 3; a++) p[k * POSE_STRIDE + a]! += start.toe[a]! - now.toe[a]!;
    }
    const last = toeAt(frames - 1);
    expect(Math.hypot(last.ankle[0]! - start.ankle[0]!, last.ankle[1]! - start.ankle[1]!)).toBeGreaterThan(0.03);
    expect(measureResponseQuality(HUMANOID, input(p, 0, frames - 1)).footSkateCm).toBeLessThan(0.05);
  });

  test('the slide is the farthest from where the foot was planted, not the path of a back-and-forth jitter', () => {
    const p = restTrack(40);
    for (let k = 0; k < 40; k++) p[k * POSE_STRIDE] = k % 2 ? 0.004 : 0;
    const bodies = new Float32Array(40 * BODY_FRAME_STRIDE);
    computeBodyTransforms(HUMANOID, p, 40, bodies);
    expect(footSkate(HUMANOID, bodies, 0, 39, FPS)).toBeCloseTo(0.004, 5);
  });
});

describe('centre of mass, fall and active time', () => {
  test('comShift is the displacement of the centre of mass from t0 to t1', () => {
    const p = restTrack(30);
    for (let k = 0; k < 30; k++) p[k * POSE_STRIDE] = k < 10 ? 0 : k < 20 ? (0.2 * (k - 10)) / 10 : 0.2;
    const q = measureResponseQuality(HUMANOID, input(p, 10, 20));
    expect(q.comShift[0]).toBeCloseTo(0.2, 5);
    expect(q.comShift[1]).toBeCloseTo(0, 5);
    expect(q.comShift[2]).toBeCloseTo(0, 5);
  });

  test('a pelvis that drops below the fall height in the middle and gets up again fell', () => {
    const p = restTrack(30);
    p[15 * POSE_STRIDE + 1] = 0.2;
    expect(measureResponseQuality(HUMANOID, input(p, 10, 20)).fell).toBe(true);
    // a duck as deep as the captured dodges' (their pelvis at 0.48 m) is not a fall
    const d = restTrack(30);
    d[15 * POSE_STRIDE + 1] = 0.45;
    expect(measureResponseQuality(HUMANOID, input(d, 10, 20)).fell).toBe(false);
    const r = restTrack(30);
    r[5 * POSE_STRIDE + 1] = 0.2; // before the impact: not a fall of the response
    expect(measureResponseQuality(HUMANOID, input(r, 10, 20)).fell).toBe(false);
  });

  test('activeTime is the transition minus the delay, negative when the hand-over comes first', () => {
    const p = restTrack(30);
    expect(measureResponseQuality(HUMANOID, input(p, 10, 22, { delay: 0.1 })).activeTime).toBeCloseTo(0.1, 9);
    expect(measureResponseQuality(HUMANOID, input(p, 10, 13, { delay: 0.1 })).activeTime).toBeCloseTo(-0.05, 9);
  });

  test('uses the body transforms it is given', () => {
    const p = restTrack(30);
    const bodies = new Float32Array(30 * BODY_FRAME_STRIDE);
    computeBodyTransforms(HUMANOID, p, 30, bodies);
    bodies[12 * BODY_FRAME_STRIDE + 1] = 0.3; // the pelvis of frame 12 only in the given transforms
    expect(measureResponseQuality(HUMANOID, input(p, 10, 20, { recipientBodies: bodies })).fell).toBe(true);
  });
});

describe('errors', () => {
  test('tracks of different lengths, or a transition outside them, are refused', () => {
    const p = restTrack(30);
    expect(() => measureResponseQuality(HUMANOID, input(p, 10, 20, { attackerPoses: farAttacker(29) }))).toThrow(/Burst.Quality: .*equal length/);
    expect(() => measureResponseQuality(HUMANOID, input(p, 10, 30))).toThrow(/Burst.Quality: transition frames \[10, 30\]/);
    expect(() => measureResponseQuality(HUMANOID, input(p, 12, 11))).toThrow(/Burst.Quality/);
  });
});
