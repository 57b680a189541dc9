/**
 * The strike of an attacker clip, found from the motion alone (no per-clip table): the hand or
 * foot with the highest peak speed is the striking body, and the strike lands at its greatest
 * horizontal reach from the attacker's root near that peak. The scene is then placed so that this
 * body reaches into the recipient's target (trunk or head) by a set depth.
 */
import { BODY_COUNT, BODY_FRAME_STRIDE, BODY_STRIDE } from '../character/layout.ts';
import type { Clip } from '../motion/clip.ts';
import { segmentDistanceSq, type Proxies } from './proxies.ts';

/** Bodies that can deliver a strike: the hands and the feet. */
export const STRIKING_BODIES: readonly number[] = [6, 9, 12, 15];
/** Where a strike is aimed: the recipient's trunk (pelvis, abdomen, chest) and head (a mask over bodies). */
export const TARGET_MASK = 0b1111;
/** How deep the striking body reaches into the recipient's trunk or head at the default distance, metres. */
export const DEFAULT_STRIKE_DEPTH = 0.06;
/** Half-width of the window around the peak speed in which the strike's full reach is sought, seconds. */
export const STRIKE_WINDOW = 0.25;
/** The strike's depth is measured over this long either side of its moment, seconds. */
export const DEPTH_WINDOW = 0.1;

/** The strike: which body delivers it, when and how fast. */
export interface Strike {
  body: number;
  /**
   * Time in the attacker clip where the strike lands, seconds: the striking body's greatest
   * horizontal reach from the attacker's root within STRIKE_WINDOW of its peak speed.
   */
  clipTime: number;
  /** Peak speed of the striking body's frame origin, m/s. */
  peakSpeed: number;
}

/** The bodies of a striking limb, from the trunk out (upper arm, forearm, hand; or thigh, shin, foot). */
export function strikingLimb(body: number): number[] {
  return [body - 2, body - 1, body];
}

/** Finds the strike of an attacker clip from `start`: the hand or foot with the highest peak speed. */
export function findStrike(clip: Clip, start: number): Strike {
  const bodies = clip.bodies;
  let body = STRIKING_BODIES[0]!, peak = 0, peakFrame = 0;
  const f0 = Math.max(1, Math.ceil(start * clip.fps));
  for (let f = f0; f < clip.frameCount; f++) {
    for (const b of STRIKING_BODIES) {
      const p = (f - 1) * BODY_FRAME_STRIDE + b * BODY_STRIDE, q = f * BODY_FRAME_STRIDE + b * BODY_STRIDE;
      const v = Math.hypot(bodies[q]! - bodies[p]!, bodies[q + 1]! - bodies[p + 1]!, bodies[q + 2]! - bodies[p + 2]!) * clip.fps;
      if (v > peak) {
        peak = v; body = b; peakFrame = f;
      }
    }
  }
  const w = Math.round(STRIKE_WINDOW * clip.fps);
  let reach = -1, reachFrame = peakFrame;
  for (let f = Math.max(f0 - 1, peakFrame - w); f <= Math.min(clip.frameCount - 1, peakFrame + w); f++) {
    const o = f * BODY_FRAME_STRIDE, q = o + body * BODY_STRIDE;
    const r = Math.hypot(bodies[q]! - bodies[o]!, bodies[q + 2]! - bodies[o + 2]!);
    if (r > reach) {
      reach = r; reachFrame = f;
    }
  }
  return { body, clipTime: reachFrame / clip.fps, peakSpeed: peak };
}

const _strike = new Float64Array(6);
const _target = new Float64Array(6);

/**
 * How deep (metres) the striking body's proxy reaches into the target bodies, over sampled
 * moments: `strikeSeg[i]` and `targetSeg[i]` are both characters' world segments (6 floats a body)
 * at moment i, the target's taken at distance 0 along (dx, dz); the target is moved by `dist`.
 */
export function strikeDepthAt(proxies: Proxies, body: number, strikeSeg: Float64Array[], targetSeg: Float64Array[], dx: number, dz: number, dist: number): number {
  let best = -Infinity;
  const rs = proxies[7 * body + 6]!;
  for (let i = 0; i < strikeSeg.length; i++) {
    _strike.set(strikeSeg[i]!.subarray(6 * body, 6 * body + 6));
    const t = targetSeg[i]!;
    for (let j = 0; j < BODY_COUNT; j++) {
      if (((TARGET_MASK >> j) & 1) === 0) continue;
      for (let e = 0; e < 6; e += 3) {
        _target[e] = t[6 * j + e]! + dx * dist;
        _target[e + 1] = t[6 * j + e + 1]!;
        _target[e + 2] = t[6 * j + e + 2]! + dz * dist;
      }
      best = Math.max(best, rs + proxies[7 * j + 6]! - Math.sqrt(segmentDistanceSq(_strike, 0, _target, 0)));
    }
  }
  return best;
}

/**
 * Slack of the scan's skipping, metres: above the rounding of the depth and the error of
 * segmentDistanceSq's near-parallel fallback (at most 1e-6 m^2 over the longer segment's length:
 * under 2e-5 m for proxies 6 cm long or more).
 */
export const SKIP_SLACK = 1e-4;

const _grid: number[] = [];
const _depth: number[] = [];

/**
 * The distance along (dx, dz) at which the strike reaches `depth` into the target: the largest one
 * on a 1 cm grid from maxD down to minD (the depth is not monotonic near the attacker, so the scan
 * runs inward from far away). Where no distance reaches it, the distance of the deepest reach.
 *
 * The reach is measured at every grid distance that could be the answer and at no other: moving
 * the target by x changes every segment distance, so the depth too, by at most |x| (1-Lipschitz),
 * so a depth r at one distance rules out every distance within (goal - r) of it. The answer is the
 * one the full scan gives.
 */
export function strikeDistance(
  proxies: Proxies, body: number, strikeSeg: Float64Array[], targetSeg: Float64Array[], dx: number, dz: number,
  depth: number, minD: number, maxD: number,
): { distance: number; depth: number } {
  // The grid as the full scan steps it (the same rounding).
  let n = 0;
  for (let d = maxD; d >= minD - 1e-9; d -= 0.01) {
    _grid[n] = d;
    _depth[n++] = NaN;
  }
  const at = (i: number): number => {
    let r = _depth[i]!;
    if (Number.isNaN(r)) r = _depth[i] = strikeDepthAt(proxies, body, strikeSeg, targetSeg, dx, dz, _grid[i]!);
    return r;
  };
  /** The next grid index after i whose depth could reach `goal`, given the depth r at i. */
  const next = (i: number, r: number, goal: number): number => {
    const reach = goal - r - SKIP_SLACK;
    let j = i + 1;
    while (j < n && _grid[i]! - _grid[j]! < reach) j++;
    return j;
  };
  // The first distance that reaches the goal.
  let most = -Infinity;
  for (let i = 0; i < n; ) {
    const r = at(i);
    if (r >= depth) return { distance: _grid[i]!, depth: r };
    if (r > most) most = r;
    i = next(i, r, depth);
  }
  // None does: the first deepest. A distance that cannot reach the deepest measured cannot be it.
  let bestD = minD, bestDepth = -Infinity;
  for (let i = 0; i < n; ) {
    const r = at(i);
    if (r > bestDepth) {
      bestDepth = r; bestD = _grid[i]!;
    }
    if (r > most) most = r;
    i = next(i, r, most);
  }
  return { distance: bestD, depth: bestDepth };
}
