/**
 * The reach term of the match distance: how far a library window's motion carries the body,
 * against how far the hit should carry it.
 *
 * The window distance D (window.ts) compares poses over a third of a second. Right after a hit the
 * struck body still looks like its pre-hit pose, so D alone finds a standing frame for a hard hit
 * and a light one alike, and what follows (a fall, a step back, a stance held) is left to chance:
 * a fall clip's first second is often a stance too. The reach term states what the hit implies:
 *
 *   R(q, f) = w max(0, |R(-h_q) r* - r(f)| / max(1 m, |r*|) - tol)
 *
 * where r(f) is the library motion's reach after frame f: the horizontal displacement of the
 * centre of mass over the REACH_HORIZON after it that is farthest from where it starts (so a
 * reaction that starts late in the horizon, or goes out and comes back, still counts in full), in
 * frame f's heading frame; r* is the query's target (world x, z), given by the caller: the no-hit
 * motion's displacement over the same horizon plus the blow's velocity change carried for a time
 * (the response's hitReach); h_q is the heading of the query window's first frame (as D aligns
 * it). The difference counts relative to the target's length (at least a metre), so a walker's
 * 2.4 m of reach is matched as loosely as a stagger's metre. Within `tol` of the target a reach
 * costs nothing, so D alone chooses among the candidates that carry the body about as far as the
 * hit should; beyond it the term grows by w (in D's units) per target length.
 * R >= 0, so every lower bound on D is one on D + R and the search stays exact for D + R.
 */
import { BODY_COUNT, BODY_FRAME_STRIDE, BODY_STRIDE } from '../character/layout.ts';

/** The reach looks this far ahead of a window's first frame (seconds), or to the clip's end. */
export const REACH_HORIZON = 2;

/** A query's reach target. */
export interface ReachTarget {
  /** Horizontal centre-of-mass displacement the hit should lead to over REACH_HORIZON, world (x, z), metres. */
  reach: readonly [number, number];
  /** Weight per target length (at least 1 m) of reach difference beyond the tolerance, in units of D (weighted metres); >= 0. */
  weight: number;
  /** Reach differences up to this fraction of the target's length (at least 1 m) cost nothing; >= 0. */
  tolerance: number;
}

/** Horizontal centre of mass (x, z) of the body transforms at offset fo into out[oo], out[oo + 1]. */
export function frameComXZ(frames: ArrayLike<number>, fo: number, mass: Float64Array, com: Float64Array, out: Float64Array, oo: number): void {
  let total = 0, cx = 0, cz = 0;
  for (let b = 0; b < BODY_COUNT; b++) {
    const o = fo + b * BODY_STRIDE;
    const x = frames[o + 3]!, y = frames[o + 4]!, z = frames[o + 5]!, w = frames[o + 6]!;
    const vx = com[3 * b]!, vy = com[3 * b + 1]!, vz = com[3 * b + 2]!;
    // x and z of q * v (the body's centre-of-mass offset turned into the world).
    const tx = 2 * (y * vz - z * vy);
    const ty = 2 * (z * vx - x * vz);
    const tz = 2 * (x * vy - y * vx);
    const rx = vx + w * tx + (y * tz - z * ty);
    const rz = vz + w * tz + (x * ty - y * tx);
    cx += mass[b]! * (frames[o]! + rx);
    cz += mass[b]! * (frames[o + 2]! + rz);
    total += mass[b]!;
  }
  out[oo] = cx / total;
  out[oo + 1] = cz / total;
}

/**
 * Per frame of a database (clips back to back at `rate`, clip c at clipStart[c] ..), the reach
 * r(f) of the motion after it (see the file comment), in the frame's own heading frame (align:
 * cos h, sin h at f * alignStride; rotated by -h as window.ts localises positions): 2 floats a
 * frame, metres; 0 for a clip's last frame.
 */
export function windowReach(
  frames: Float32Array,
  align: Float64Array,
  alignStride: number,
  clipStart: Int32Array,
  rate: number,
  mass: Float64Array,
  com: Float64Array,
): Float64Array {
  const total = clipStart[clipStart.length - 1]!;
  const c = new Float64Array(2 * total);
  for (let f = 0; f < total; f++) frameComXZ(frames, f * BODY_FRAME_STRIDE, mass, com, c, 2 * f);
  const out = new Float64Array(2 * total);
  const H = Math.max(1, Math.round(REACH_HORIZON * rate));
  for (let k = 0; k + 1 < clipStart.length; k++) {
    const end = clipStart[k + 1]! - 1;
    for (let f = clipStart[k]!; f < end; f++) {
      let dx = 0, dz = 0, far = 0;
      const stop = Math.min(end, f + H);
      for (let g = f + 1; g <= stop; g++) {
        const x = c[2 * g]! - c[2 * f]!, z = c[2 * g + 1]! - c[2 * f + 1]!;
        const d = x * x + z * z;
        if (d > far) {
          far = d;
          dx = x;
          dz = z;
        }
      }
      const cs = align[f * alignStride]!, sn = align[f * alignStride + 1]!;
      out[2 * f] = cs * dx - sn * dz;
      out[2 * f + 1] = sn * dx + cs * dz;
    }
  }
  return out;
}

/** Throws unless `m` is a valid reach target; `where` names it in the message. */
export function checkReachTarget(m: ReachTarget, where: string): void {
  if (typeof m !== 'object' || m === null) throw new Error(`${where}: expected { reach: [x, z], weight, tolerance }, got ${String(m)}`);
  const v = m.reach as ArrayLike<number> | undefined;
  if (v === undefined || v === null || typeof v !== 'object' || v.length !== 2 || !Number.isFinite(v[0]) || !Number.isFinite(v[1])) {
    throw new Error(`${where}: reach: expected two finite numbers [x, z] in metres, got ${v === undefined || v === null ? String(v) : `[${Array.from(v).join(', ')}]`}`);
  }
  for (const k of ['weight', 'tolerance'] as const) {
    if (typeof m[k] !== 'number' || !Number.isFinite(m[k]) || m[k] < 0) {
      throw new Error(`${where}: ${k}: expected a finite number >= 0, got ${String(m[k])}`);
    }
  }
}

/** A query's reach target in each hand-over window's heading frame, ready for reachTerm. */
export interface LocalReach {
  /** 2 floats per hand-over start: the target turned by -h of that window's first frame. */
  target: Float64Array;
  /** 0: no reach term. */
  weight: number;
  tolerance: number;
  /** The target's length, at least 1 m: reach differences count relative to it. */
  scale: number;
}

/**
 * Checks `target` and turns it into each of nq hand-over windows' heading frames (align: cos h,
 * sin h at qi * alignStride; rotation by -h, as window.ts localises positions), reusing `into`'s
 * buffer when it is large enough. Without a target, weight 0.
 */
export function localReach(target: ReachTarget | undefined, align: Float64Array, alignStride: number, nq: number, into: LocalReach): LocalReach {
  if (target === undefined) return { target: into.target, weight: 0, tolerance: 0, scale: 1 };
  checkReachTarget(target, 'Burst.Search: query: reach');
  const buf = into.target.length >= 2 * nq ? into.target : new Float64Array(2 * nq);
  const [x, z] = target.reach;
  for (let qi = 0; qi < nq; qi++) {
    const c = align[qi * alignStride]!, sn = align[qi * alignStride + 1]!;
    buf[2 * qi] = c * x - sn * z;
    buf[2 * qi + 1] = sn * x + c * z;
  }
  return { target: buf, weight: target.weight, tolerance: target.tolerance, scale: Math.max(1, Math.sqrt(x * x + z * z)) };
}

/** The reach term R of library window f (its reach in `reach`, 2 floats a frame) against hand-over start qi. */
export function reachTerm(q: LocalReach, reach: Float64Array, f: number, qi: number): number {
  const dx = q.target[2 * qi]! - reach[2 * f]!, dz = q.target[2 * qi + 1]! - reach[2 * f + 1]!;
  const d = Math.sqrt(dx * dx + dz * dz) / q.scale - q.tolerance;
  return d > 0 ? q.weight * d : 0;
}

/**
 * Boxes per node of the feature tree over its windows' reaches (reachBoxes). A node groups
 * windows by pose, and like poses go on to carry the body anywhere: one box over a leaf's 8
 * reaches spans about a metre on the shipped library, and at the depths where the search stops
 * its bound on R was about two thirds of the least R over the node's windows. The reaches fall in
 * a few tight clusters, so 8 boxes bound R as well as that least does at the leaves (on the
 * pipeline's queries on the paper-size library: leaves expanded 3,280 -> 1,270, node bounds
 * 18,900 -> 11,600, as with the exact least; 4 boxes: 1,760 leaves).
 */
export const REACH_BOXES = 8;

/**
 * The reach boxes of every node of a tree whose nodes hold the windows window[begin[u] .. end[u])
 * (first frames; their reaches in `reach`, 2 floats a frame): per node REACH_BOXES boxes (min x,
 * max x, min z, max z), made by halving the node's reaches at the median of the box's longer side,
 * a box repeated where the reaches run out. Deterministic (ties by position). Allocates the result.
 */
export function reachBoxes(reach: Float64Array, window: Int32Array, begin: Int32Array, end: Int32Array, count: number): Float64Array {
  const K = REACH_BOXES;
  const out = new Float64Array(count * K * 4);
  let order: number[] = [];
  const split = (lo: number, hi: number, slot: number, slots: number): void => {
    let x0 = Infinity, x1 = -Infinity, z0 = Infinity, z1 = -Infinity;
    for (let k = lo; k < hi; k++) {
      const f = order[k]!;
      const x = reach[2 * f]!, z = reach[2 * f + 1]!;
      if (x < x0) x0 = x;
      if (x > x1) x1 = x;
      if (z < z0) z0 = z;
      if (z > z1) z1 = z;
    }
    if (slots === 1 || hi - lo <= 1) {
      for (let j = slot; j < slot + slots; j++) out.set([x0, x1, z0, z1], 4 * j);
      return;
    }
    const c = x1 - x0 >= z1 - z0 ? 0 : 1;
    const part = order.slice(lo, hi).sort((a, b) => reach[2 * a + c]! - reach[2 * b + c]! || a - b);
    for (let k = lo; k < hi; k++) order[k] = part[k - lo]!;
    const m = (lo + hi) >> 1;
    split(lo, m, slot, slots >> 1);
    split(m, hi, slot + (slots >> 1), slots >> 1);
  };
  for (let u = 0; u < count; u++) {
    order = Array.from(window.subarray(begin[u]!, end[u]!));
    split(0, order.length, u * K, K);
  }
  return out;
}

/**
 * A lower bound on R over the windows of node u against hand-over start qi: the target's distance
 * to the nearest of the node's reach boxes (reachBoxes), a hair under the exact bound so that
 * rounding never prunes a window whose sum would be kept.
 */
export function reachTermBound(q: LocalReach, boxes: Float64Array, u: number, qi: number): number {
  const x = q.target[2 * qi]!, z = q.target[2 * qi + 1]!;
  let near = Infinity;
  for (let o = 4 * REACH_BOXES * u, e = o + 4 * REACH_BOXES; o < e && near > 0; o += 4) {
    const dx = x < boxes[o]! ? boxes[o]! - x : x > boxes[o + 1]! ? x - boxes[o + 1]! : 0;
    const dz = z < boxes[o + 2]! ? boxes[o + 2]! - z : z > boxes[o + 3]! ? z - boxes[o + 3]! : 0;
    const d = dx * dx + dz * dz;
    if (d < near) near = d;
  }
  const d = Math.sqrt(near) / q.scale - q.tolerance;
  return d > 0 ? q.weight * d * (1 - 1e-9) : 0;
}

/**
 * The least of reachTermBound over hand-over starts begin .. end - 1, the same bit for bit: the
 * bound grows with the squared distance `near`, so it is taken once, of the least one, and the
 * scan stops as soon as that bound is 0.
 */
export function reachGroupBound(q: LocalReach, boxes: Float64Array, u: number, begin: number, end: number): number {
  let near = Infinity;
  const o0 = 4 * REACH_BOXES * u;
  const e0 = o0 + 4 * REACH_BOXES;
  for (let qi = begin; qi < end; qi++) {
    const x = q.target[2 * qi]!, z = q.target[2 * qi + 1]!;
    let least = near;
    for (let o = o0; o < e0 && least > 0; o += 4) {
      const dx = x < boxes[o]! ? boxes[o]! - x : x > boxes[o + 1]! ? x - boxes[o + 1]! : 0;
      const dz = z < boxes[o + 2]! ? boxes[o + 2]! - z : z > boxes[o + 3]! ? z - boxes[o + 3]! : 0;
      const d = dx * dx + dz * dz;
      if (d < least) least = d;
    }
    if (least < near) {
      near = least;
      if (Math.sqrt(near) / q.scale - q.tolerance <= 0) return 0;
    }
  }
  const d = Math.sqrt(near) / q.scale - q.tolerance;
  return d > 0 ? q.weight * d * (1 - 1e-9) : 0;
}

/**
 * The cut-off left for D once a candidate's reach term m is counted, a hair above cut - m so that
 * rounding never stops a sum the full comparison d + m <= cut would keep.
 */
export function less(cut: number, m: number): number {
  return m === 0 ? cut : (cut - m) * (1 + 1e-12) + 1e-12;
}
