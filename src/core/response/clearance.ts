/**
 * Keeping the two characters apart on the final frames: the attacker stopped by the body it hit
 * (pushAttackerClear), and the clock of the time spent keeping them apart.
 */
import { BODY_COUNT, BODY_FRAME_STRIDE, POSE_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import { computeBodyTransforms } from '../motion/fk.ts';
import type { ResponseOptions } from './options.ts';
import { capsuleProxies, deepestOverlap, worldSegments } from './proxies.ts';
import { STEP_MIN_FRAMES, stepFeet } from './swing.ts';
/**
 * Wall time spent keeping the characters apart since the module loaded (moveAwayForPush and
 * pushAttackerClear), ms, and its calls: the respond bench's stage breakdown reads it (the
 * pipeline's own Timings count it in blendMs).
 */
export const clearanceClock = { ms: 0, calls: 0 };

/** pushAttackerClear's tent, frames either side, and its largest push, metres. */
export const ATTACKER_PUSH_TENT = 12;
export const MAX_ATTACKER_PUSH = 0.5;

/**
 * The attacker stopped by the body it hit: after a strike the attacker's clip plays on as captured
 * (a punch's lunge carries its arm half a metre past where the struck body stood), so from frame
 * `from` on, wherever the attacker's frame comes into the recipient's by more than
 * maxCharacterOverlap, the attacker's root is pushed horizontally away from the recipient's root by
 * the least amount that clears it (bisection, at most MAX_ATTACKER_PUSH), and every frame moves by
 * the largest such push carried by a tent of ATTACKER_PUSH_TENT frames either side (none before
 * `from`: the frames up to it are as captured). A push can bring another part of the attacker into
 * the recipient at a neighbouring frame, so this runs a few rounds, each on the frames as the last
 * left them. The recipient keeps the motion the physics and the found clip gave it. Run on the
 * final tracks (after keepAboveGround, whose lifts move bodies too). In place; returns how many
 * frames needed a push in the first round.
 */
export function pushAttackerClear(def: CharacterDefinition, o: ResponseOptions, ap: Float32Array, rp: Float32Array, from: number): number {
  const t0 = performance.now();
  try {
    const before = ap.slice();
    const r = pushAttacker(def, o, ap, rp, from);
    if (r.frames > 0) {
      stepPushedFeet(def, ap, before, from);
      // A stepping leg can reach into the recipient: what it overlaps is pushed as ever.
      pushAttacker(def, o, ap, rp, from);
    }
    return r.frames;
  } finally {
    clearanceClock.ms += performance.now() - t0;
    clearanceClock.calls++;
  }
}

/**
 * What pushAttackerClear did: how many frames needed a push in the first round, the largest
 * horizontal shift it gave a frame (metres), and the most overlap left where a push of
 * MAX_ATTACKER_PUSH did not clear a frame (metres beyond maxCharacterOverlap).
 */
export interface AttackerPush {
  frames: number;
  largest: number;
  left: number;
}

/** pushAttackerClear's work, on tracks at any rate: `tent` is the tent's half-width in frames. */
export function pushAttacker(def: CharacterDefinition, o: ResponseOptions, ap: Float32Array, rp: Float32Array, from: number, tent = ATTACKER_PUSH_TENT): AttackerPush {
  const n = Math.min(ap.length, rp.length) / POSE_STRIDE;
  const out: AttackerPush = { frames: 0, largest: 0, left: 0 };
  if (from >= n) return out;
  const total = new Float64Array(2 * n);
  const proxies = capsuleProxies(def);
  const bodies = new Float32Array(BODY_FRAME_STRIDE);
  const aSeg = new Float64Array(6 * BODY_COUNT);
  const pose = new Float32Array(POSE_STRIDE);
  const need = new Float64Array(n), dirX = new Float64Array(n), dirZ = new Float64Array(n);
  const push = new Float64Array(2 * n);
  // The recipient does not move: its segments at each frame, once for every round.
  const stride = 6 * BODY_COUNT;
  const rAll = new Float64Array((n - from) * stride);
  for (let k = from; k < n; k++) {
    computeBodyTransforms(def, rp.subarray(k * POSE_STRIDE, (k + 1) * POSE_STRIDE), 1, bodies);
    worldSegments(proxies, bodies, 0, rAll.subarray((k - from) * stride));
  }
  let rSeg = rAll.subarray(0, stride);
  const overlapAt = (k: number, dx: number, dz: number, s: number) => {
    pose.set(ap.subarray(k * POSE_STRIDE, (k + 1) * POSE_STRIDE));
    pose[0]! += dx * s;
    pose[2]! += dz * s;
    computeBodyTransforms(def, pose, 1, bodies);
    worldSegments(proxies, bodies, 0, aSeg);
    return deepestOverlap(proxies, aSeg, rSeg, 0xffff, o.maxCharacterOverlap).depth;
  };
  const R = tent;
  for (let round = 0; round < 4; round++) {
    need.fill(0);
    let count = 0;
    for (let k = from; k < n; k++) {
      const ko = k * POSE_STRIDE;
      rSeg = rAll.subarray((k - from) * stride, (k - from + 1) * stride);
      let dx = ap[ko]! - rp[ko]!, dz = ap[ko + 2]! - rp[ko + 2]!;
      const len = Math.hypot(dx, dz) || 1;
      dx /= len;
      dz /= len;
      if (overlapAt(k, dx, dz, 0) <= o.maxCharacterOverlap) continue;
      let lo = 0, hi = MAX_ATTACKER_PUSH;
      const atMost = overlapAt(k, dx, dz, hi);
      if (atMost > o.maxCharacterOverlap) {
        lo = hi;
        out.left = Math.max(out.left, atMost - o.maxCharacterOverlap);
      } else {
        for (let i = 0; i < 10; i++) {
          const u = (lo + hi) / 2;
          if (overlapAt(k, dx, dz, u) <= o.maxCharacterOverlap) hi = u;
          else lo = u;
        }
      }
      need[k] = lo === MAX_ATTACKER_PUSH ? lo : hi;
      dirX[k] = dx;
      dirZ[k] = dz;
      count++;
    }
    if (count === 0) break;
    if (round === 0) out.frames = count;
    push.fill(0);
    for (let k = from; k < n; k++) {
      let best = 0;
      for (let j = Math.max(from, k - R); j <= Math.min(n - 1, k + R); j++) {
        if (need[j] === 0) continue;
        // the rising side starts no earlier than `from`
        const side = k < j ? Math.min(R, j - from + 1) : R;
        const w = 1 - Math.abs(k - j) / side;
        if (w > 0 && need[j]! * w > best) {
          best = need[j]! * w;
          push[2 * k] = dirX[j]! * best;
          push[2 * k + 1] = dirZ[j]! * best;
        }
      }
    }
    for (let k = from; k < n; k++) {
      ap[k * POSE_STRIDE]! += push[2 * k]!;
      ap[k * POSE_STRIDE + 2]! += push[2 * k + 1]!;
      total[2 * k]! += push[2 * k]!;
      total[2 * k + 1]! += push[2 * k + 1]!;
      out.largest = Math.max(out.largest, Math.hypot(total[2 * k]!, total[2 * k + 1]!));
    }
  }
  return out;
}

/**
 * The pushed attacker steps: while the push grows or shrinks, the root moves under feet its clip
 * plants, and they would slide with it (measured on the quality grid: 17 of 96 responses slid an
 * attacker foot more than 5 cm beyond its own clip's, up to 54 cm; two-bone IK holding them does
 * not reach a 30-69 cm push). Over each run of frames where the push changes, a foot down at both
 * ends of the run in different places takes a step between them (swing.ts stepFeet: a stagger
 * step, the root and the run's first and last frames untouched). In place.
 */
function stepPushedFeet(def: CharacterDefinition, ap: Float32Array, before: Float32Array, from: number): void {
  const n = ap.length / POSE_STRIDE;
  const moving = (k: number) => {
    const a = k * POSE_STRIDE, b = (k - 1) * POSE_STRIDE;
    return Math.abs(ap[a]! - before[a]! - (ap[b]! - before[b]!)) + Math.abs(ap[a + 2]! - before[a + 2]! - (ap[b + 2]! - before[b + 2]!)) > 1e-6;
  };
  for (let k = Math.max(1, from); k < n; ) {
    if (!moving(k)) { k++; continue; }
    const s = k - 1;
    while (k < n && moving(k)) k++;
    const e = Math.min(n - 1, k);
    if (e - s >= STEP_MIN_FRAMES + 1) stepFeet(def, ap.subarray(s * POSE_STRIDE, (e + 1) * POSE_STRIDE), e - s + 1);
  }
}
