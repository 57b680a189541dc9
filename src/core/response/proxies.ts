/**
 * Capsule proxies of a character's bodies, for the kinematic contact check at 30 fps (paper
 * section 5: "looks for the first contact at 30 fps") and for ground-penetration figures. Capsules
 * are exact for capsule bodies; a box becomes the capsule along its longest axis whose radius is
 * the mean of its two other half-extents (the check only decides when to hand over to the
 * simulation, where the real box collides). Metres, body frames as in ../character/types.ts.
 */
import { BODY_COUNT, BODY_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';

/** Per body: segment end points a, b (body frame) and radius; 7 floats a body. */
export type Proxies = Float64Array;

export function capsuleProxies(def: CharacterDefinition): Proxies {
  const out = new Float64Array(7 * BODY_COUNT);
  for (let i = 0; i < BODY_COUNT; i++) {
    const s = def.bodies[i]!.shape;
    const c = s.center;
    let axis = 0, half = 0, r = 0;
    if (s.kind === 'capsule') {
      axis = s.axis === 'x' ? 0 : s.axis === 'y' ? 1 : 2;
      half = s.halfLength;
      r = s.radius;
    } else {
      const h = s.halfExtents;
      axis = h[0] >= h[1] && h[0] >= h[2] ? 0 : h[1] >= h[2] ? 1 : 2;
      r = (h[0] + h[1] + h[2] - h[axis]!) / 2;
      half = Math.max(0, h[axis]! - r);
    }
    const o = 7 * i;
    out[o] = c[0]; out[o + 1] = c[1]; out[o + 2] = c[2];
    out[o + 3] = c[0]; out[o + 4] = c[1]; out[o + 5] = c[2];
    out[o + axis] = c[axis]! - half;
    out[o + 3 + axis] = c[axis]! + half;
    out[o + 6] = r;
  }
  return out;
}

/**
 * World segments of every body's proxy for one frame of body transforms: 6 floats a body
 * (a then b) into `out`.
 */
export function worldSegments(proxies: Proxies, bodies: ArrayLike<number>, offset: number, out: Float64Array): void {
  for (let i = 0; i < BODY_COUNT; i++) {
    const t = offset + i * BODY_STRIDE;
    const px = bodies[t]!, py = bodies[t + 1]!, pz = bodies[t + 2]!;
    const qx = bodies[t + 3]!, qy = bodies[t + 4]!, qz = bodies[t + 5]!, qw = bodies[t + 6]!;
    for (let e = 0; e < 2; e++) {
      const v = 7 * i + 3 * e;
      const vx = proxies[v]!, vy = proxies[v + 1]!, vz = proxies[v + 2]!;
      const tx = 2 * (qy * vz - qz * vy);
      const ty = 2 * (qz * vx - qx * vz);
      const tz = 2 * (qx * vy - qy * vx);
      const o = 6 * i + 3 * e;
      out[o] = px + vx + qw * tx + (qy * tz - qz * ty);
      out[o + 1] = py + vy + qw * ty + (qz * tx - qx * tz);
      out[o + 2] = pz + vz + qw * tz + (qx * ty - qy * tx);
    }
  }
}

/** Squared distance between segments p0-p1 and q0-q1 (6 floats each at po, qo). */
export function segmentDistanceSq(p: Float64Array, po: number, q: Float64Array, qo: number): number {
  const d1x = p[po + 3]! - p[po]!, d1y = p[po + 4]! - p[po + 1]!, d1z = p[po + 5]! - p[po + 2]!;
  const d2x = q[qo + 3]! - q[qo]!, d2y = q[qo + 4]! - q[qo + 1]!, d2z = q[qo + 5]! - q[qo + 2]!;
  const rx = p[po]! - q[qo]!, ry = p[po + 1]! - q[qo + 1]!, rz = p[po + 2]! - q[qo + 2]!;
  const a = d1x * d1x + d1y * d1y + d1z * d1z;
  const e = d2x * d2x + d2y * d2y + d2z * d2z;
  const f = d2x * rx + d2y * ry + d2z * rz;
  let s = 0, t = 0;
  if (a <= 1e-12 && e <= 1e-12) {
    s = 0; t = 0;
  } else if (a <= 1e-12) {
    t = clamp01(f / e);
  } else {
    const c = d1x * rx + d1y * ry + d1z * rz;
    if (e <= 1e-12) {
      s = clamp01(-c / a);
    } else {
      const b = d1x * d2x + d1y * d2y + d1z * d2z;
      const denom = a * e - b * b;
      s = denom > 1e-12 ? clamp01((b * f - c * e) / denom) : 0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = clamp01(-c / a);
      } else if (t > 1) {
        t = 1;
        s = clamp01((b - c) / a);
      }
    }
  }
  const x = rx + d1x * s - d2x * t, y = ry + d1y * s - d2y * t, z = rz + d1z * s - d2z * t;
  return x * x + y * y + z * z;
}

function clamp01(v: number): number {
  return v < 0 ? 0 : v > 1 ? 1 : v;
}

/**
 * Bounding spheres of every body's proxy from its world segment: 4 floats a body into `out`, the
 * segment's midpoint and radius (half its length plus the proxy's radius), metres. Every point of
 * the capsule lies inside its sphere.
 */
export function segmentSpheres(proxies: Proxies, seg: Float64Array, out: Float64Array): void {
  for (let i = 0; i < BODY_COUNT; i++) {
    const o = 6 * i, q = 4 * i;
    const ex = seg[o + 3]! - seg[o]!, ey = seg[o + 4]! - seg[o + 1]!, ez = seg[o + 5]! - seg[o + 2]!;
    out[q] = seg[o]! + 0.5 * ex;
    out[q + 1] = seg[o + 1]! + 0.5 * ey;
    out[q + 2] = seg[o + 2]! + 0.5 * ez;
    out[q + 3] = 0.5 * Math.sqrt(ex * ex + ey * ey + ez * ez) + proxies[7 * i + 6]!;
  }
}

/**
 * Slack of the sphere rejection, metres: a pair is passed over only when its spheres show it
 * shallower than what it must beat by this much, far above the rounding of either test, so the
 * rejection never turns down a pair that the exact test would have chosen.
 */
export const REJECT_SLACK = 1e-9;

const _sphA = new Float64Array(4 * BODY_COUNT);
const _sphB = new Float64Array(4 * BODY_COUNT);

/**
 * The deepest overlap (metres, > 0 when touching) between any body of character A and any body of
 * character B, from their world segments; and which pair (the first in A-major order at that
 * depth). `maskB` restricts B's bodies. With a `floor` (metres), only overlaps deeper than it are
 * sought: when the deepest is deeper, it and its pair are as without a floor; otherwise the depth
 * returned is some value no deeper than the floor (-Infinity with pair -1, -1 when no pair could
 * reach it). Pairs whose bounding spheres (segmentSpheres) show they cannot beat the floor or the
 * deepest so far are passed over without the exact segment distance; the result is the same.
 */
export function deepestOverlap(
  proxies: Proxies,
  segA: Float64Array,
  segB: Float64Array,
  maskB = 0xffff,
  floor = -Infinity,
): { depth: number; a: number; b: number } {
  segmentSpheres(proxies, segA, _sphA);
  segmentSpheres(proxies, segB, _sphB);
  // The box around B's spheres (and A's, for the gap between the two).
  let loAx = Infinity, loAy = Infinity, loAz = Infinity, hiAx = -Infinity, hiAy = -Infinity, hiAz = -Infinity;
  let loBx = Infinity, loBy = Infinity, loBz = Infinity, hiBx = -Infinity, hiBy = -Infinity, hiBz = -Infinity;
  for (let i = 0; i < BODY_COUNT; i++) {
    const q = 4 * i;
    const x = _sphA[q]!, y = _sphA[q + 1]!, z = _sphA[q + 2]!, r = _sphA[q + 3]!;
    if (x - r < loAx) loAx = x - r;
    if (x + r > hiAx) hiAx = x + r;
    if (y - r < loAy) loAy = y - r;
    if (y + r > hiAy) hiAy = y + r;
    if (z - r < loAz) loAz = z - r;
    if (z + r > hiAz) hiAz = z + r;
    if (((maskB >> i) & 1) === 0) continue;
    const u = _sphB[q]!, v = _sphB[q + 1]!, w = _sphB[q + 2]!, t = _sphB[q + 3]!;
    if (u - t < loBx) loBx = u - t;
    if (u + t > hiBx) hiBx = u + t;
    if (v - t < loBy) loBy = v - t;
    if (v + t > hiBy) hiBy = v + t;
    if (w - t < loBz) loBz = w - t;
    if (w + t > hiBz) hiBz = w + t;
  }
  if (floor > -Infinity) {
    // Boxes apart by a gap put every pair at least that far apart (depth <= -gap); boxes that
    // meet say nothing.
    const gx = Math.max(0, loBx - hiAx, loAx - hiBx), gy = Math.max(0, loBy - hiAy, loAy - hiBy), gz = Math.max(0, loBz - hiAz, loAz - hiBz);
    const gap = Math.sqrt(gx * gx + gy * gy + gz * gz);
    if (gap > 0 && -gap <= floor - REJECT_SLACK) return { depth: -Infinity, a: -1, b: -1 };
  }
  let best = -Infinity, ba = -1, bb = -1;
  for (let i = 0; i < BODY_COUNT; i++) {
    const ri = proxies[7 * i + 6]!;
    const cx = _sphA[4 * i]!, cy = _sphA[4 * i + 1]!, cz = _sphA[4 * i + 2]!, ci = _sphA[4 * i + 3]!;
    const rowBeat = best > floor ? best : floor;
    if (rowBeat > -Infinity) {
      // A centre outside B's box lies outside every sphere of B, so each pair of the row is at
      // most ci - (the centre's distance to the box) deep.
      const x = Math.max(0, loBx - cx, cx - hiBx), y = Math.max(0, loBy - cy, cy - hiBy), z = Math.max(0, loBz - cz, cz - hiBz);
      const out = Math.sqrt(x * x + y * y + z * z);
      if (out > 0 && ci - out <= rowBeat - REJECT_SLACK) continue;
    }
    for (let j = 0; j < BODY_COUNT; j++) {
      if (((maskB >> j) & 1) === 0) continue;
      // The pair's depth is at most ci + cj - |centres|; it matters only above `beat`.
      const beat = best > floor ? best : floor;
      if (beat > -Infinity) {
        const reach = ci + _sphB[4 * j + 3]! - beat + REJECT_SLACK;
        if (reach <= 0) continue;
        const x = _sphB[4 * j]! - cx, y = _sphB[4 * j + 1]! - cy, z = _sphB[4 * j + 2]! - cz;
        if (x * x + y * y + z * z >= reach * reach) continue;
      }
      const rr = ri + proxies[7 * j + 6]!;
      const d = rr - Math.sqrt(segmentDistanceSq(segA, 6 * i, segB, 6 * j));
      if (d > best) {
        best = d; ba = i; bb = j;
      }
    }
  }
  return { depth: best, a: ba, b: bb };
}

/** The lowest point of any body proxy above the ground plane y = 0 (negative: below it), metres. */
export function lowestPoint(proxies: Proxies, seg: Float64Array): number {
  let low = Infinity;
  for (let i = 0; i < BODY_COUNT; i++) {
    const y = Math.min(seg[6 * i + 1]!, seg[6 * i + 4]!) - proxies[7 * i + 6]!;
    if (y < low) low = y;
  }
  return low;
}
