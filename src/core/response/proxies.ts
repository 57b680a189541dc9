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
 * The deepest overlap (metres, > 0 when touching) between any body of character A and any body of
 * character B, from their world segments; and which pair. `bodiesB` may be restricted by a mask.
 */
export function deepestOverlap(
  proxies: Proxies,
  segA: Float64Array,
  segB: Float64Array,
  maskB = 0xffff,
): { depth: number; a: number; b: number } {
  let best = -Infinity, ba = -1, bb = -1;
  for (let i = 0; i < BODY_COUNT; i++) {
    const ri = proxies[7 * i + 6]!;
    for (let j = 0; j < BODY_COUNT; j++) {
      if (((maskB >> j) & 1) === 0) continue;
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
