import { describe, expect, test } from 'vitest';
import { BODY_COUNT, BODY_FRAME_STRIDE, POSE_STRIDE } from '../../src/core/character/layout.ts';
import { HUMANOID, HUMANOID_STANDING_ROOT_HEIGHT } from '../../src/core/character/humanoid.ts';
import { computeBodyTransforms } from '../../src/core/motion/fk.ts';
import { ATTACKER_PUSH_TENT, MAX_ATTACKER_PUSH, pushAttacker, pushAttackerClear } from '../../src/core/response/clearance.ts';
import { DEFAULT_RESPONSE_OPTIONS } from '../../src/core/response/options.ts';
import { capsuleProxies, deepestOverlap, worldSegments } from '../../src/core/response/proxies.ts';
import { footSkate } from '../../src/core/response/quality.ts';

const o = DEFAULT_RESPONSE_OPTIONS;

/** A standing track (identity joints, root 0.95 m up) of `frames` frames, its root at (x(k), z(k)). */
function track(frames: number, x: (k: number) => number, z: (k: number) => number): Float32Array {
  const p = new Float32Array(frames * POSE_STRIDE);
  for (let k = 0; k < frames; k++) {
    const b = k * POSE_STRIDE;
    p[b] = x(k);
    p[b + 1] = 0.95;
    p[b + 2] = z(k);
    for (let q = 3; q < POSE_STRIDE; q += 4) p[q + b + 3] = 1;
  }
  return p;
}

function overlapAt(a: Float32Array, r: Float32Array, k: number): number {
  const proxies = capsuleProxies(HUMANOID);
  const ba = new Float32Array(BODY_FRAME_STRIDE), br = new Float32Array(BODY_FRAME_STRIDE);
  const sa = new Float64Array(6 * BODY_COUNT), sr = new Float64Array(6 * BODY_COUNT);
  computeBodyTransforms(HUMANOID, a.subarray(k * POSE_STRIDE, (k + 1) * POSE_STRIDE), 1, ba);
  computeBodyTransforms(HUMANOID, r.subarray(k * POSE_STRIDE, (k + 1) * POSE_STRIDE), 1, br);
  worldSegments(proxies, ba, 0, sa);
  worldSegments(proxies, br, 0, sr);
  return deepestOverlap(proxies, sa, sr).depth;
}

describe('the attacker stopped by the body it hit (pushAttackerClear)', () => {
  const frames = 60, from = 10;
  // The recipient stands at the origin; the attacker walks in from 1.2 m away to 0.15 m (well into it) and back out.
  const rp = track(frames, () => 0, () => 0);
  const z = (k: number) => -1.2 + 1.05 * Math.sin((Math.PI * k) / (frames - 1));
  const before = track(frames, () => 0.05, z);

  test('from `from` on, no frame comes into the recipient by more than the allowance, pushed away from it, smoothly', () => {
    const ap = before.slice();
    const worstBefore = Math.max(...Array.from({ length: frames }, (_, k) => overlapAt(before, rp, k)));
    expect(worstBefore).toBeGreaterThan(0.04);
    expect(pushAttackerClear(HUMANOID, o, ap, rp, from)).toBeGreaterThan(0);
    for (let k = from; k < frames; k++) expect(overlapAt(ap, rp, k), `frame ${k}`).toBeLessThanOrEqual(o.maxCharacterOverlap + 1e-4);
    let prev = 0;
    for (let k = 0; k < frames; k++) {
      const b = k * POSE_STRIDE;
      const dx = ap[b]! - before[b]!, dz = ap[b + 2]! - before[b + 2]!;
      // away from the recipient: the attacker comes from -z
      expect(dz, `frame ${k}`).toBeLessThanOrEqual(1e-6);
      const shift = Math.hypot(dx, dz);
      expect(shift).toBeLessThanOrEqual(MAX_ATTACKER_PUSH + 1e-6);
      // a tent, not a jump: at most a few rounds of the largest push over the tent's width a frame
      expect(Math.abs(shift - prev), `frame ${k}`).toBeLessThanOrEqual((4 * MAX_ATTACKER_PUSH) / ATTACKER_PUSH_TENT + 1e-6);
      prev = shift;
      // only the root moves, and only across the ground
      expect(ap[b + 1]).toBe(before[b + 1]);
      expect(Array.from(ap.subarray(b + 3, b + POSE_STRIDE))).toEqual(Array.from(before.subarray(b + 3, b + POSE_STRIDE)));
    }
    // the frames before `from` are as they were
    expect(Array.from(ap.subarray(0, from * POSE_STRIDE))).toEqual(Array.from(before.subarray(0, from * POSE_STRIDE)));
  });

  test('reports the largest shift it gave a frame (what the choice of the match charges), and no overlap left where the push cleared every frame', () => {
    const ap = before.slice();
    const r = pushAttacker(HUMANOID, o, ap, rp, from);
    let largest = 0;
    for (let k = 0; k < frames; k++) largest = Math.max(largest, Math.hypot(ap[k * POSE_STRIDE]! - before[k * POSE_STRIDE]!, ap[k * POSE_STRIDE + 2]! - before[k * POSE_STRIDE + 2]!));
    expect(r.largest).toBeGreaterThan(0.04);
    expect(r.largest).toBeCloseTo(largest, 6);
    expect(r.left).toBe(0);
  });

  test('leaves the recipient alone, and an attacker that never touches it as it was', () => {
    const rCopy = rp.slice();
    const ap = before.slice();
    pushAttackerClear(HUMANOID, o, ap, rp, from);
    expect(rp).toEqual(rCopy);
    const far = track(frames, () => 0, () => -1.5);
    const farCopy = far.slice();
    expect(pushAttackerClear(HUMANOID, o, far, rp, 0)).toBe(0);
    expect(far).toEqual(farCopy);
  });

  test('an attacker standing still that the recipient walks into steps back instead of sliding on its feet', () => {
    const n = 60;
    // The attacker stands 0.45 m in front; the recipient walks 0.4 m into it over frames 10 to 30, then stands.
    const stand = (x: (k: number) => number, z: (k: number) => number) => {
      const p = track(n, x, z);
      for (let k = 0; k < n; k++) p[k * POSE_STRIDE + 1] = HUMANOID_STANDING_ROOT_HEIGHT;
      return p;
    };
    const recipient = stand(() => 0, (k) => 0.4 * Math.min(1, Math.max(0, (k - 10) / 20)));
    const still = stand(() => 0, () => 0.45);
    const ap = still.slice();
    expect(pushAttackerClear(HUMANOID, o, ap, recipient, 0)).toBeGreaterThan(0);
    const shift = Math.max(...Array.from({ length: n }, (_, k) => ap[k * POSE_STRIDE + 2]! - 0.45));
    expect(shift).toBeGreaterThan(0.1);
    for (let k = 0; k < n; k++) expect(overlapAt(ap, recipient, k), `frame ${k}`).toBeLessThanOrEqual(o.maxCharacterOverlap + 1e-4);
    // Its feet: planted ones do not slide with the pushed root (they lift and step).
    const bodies = new Float32Array(n * BODY_FRAME_STRIDE);
    computeBodyTransforms(HUMANOID, ap, n, bodies);
    expect(footSkate(HUMANOID, bodies, 1, n - 1)).toBeLessThan(0.02);
    // (pushed without the step, the same root slides them by the whole push)
    const slid = still.slice();
    for (let k = 0; k < n; k++) slid[k * POSE_STRIDE + 2] = ap[k * POSE_STRIDE + 2]!;
    computeBodyTransforms(HUMANOID, slid, n, bodies);
    expect(footSkate(HUMANOID, bodies, 1, n - 1)).toBeGreaterThan(0.1);
  });
});
