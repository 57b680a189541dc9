/**
 * Small numeric helpers the search shares: heading (yaw about +Y) of a body rotation, slerp of
 * quaternions stored in typed arrays, and the geodesic angle between two rotations.
 *
 * Frames: Y up, right-handed (three.js). Quaternions are stored (x, y, z, w). Angles in radians.
 * Nothing here allocates.
 */
import { dacos, datan2, dsin } from '../motion/dmath.ts';

/**
 * Heading of a rotation: the yaw h about +Y such that rotating +Z by h about +Y points along the
 * ground-plane projection of the rotated +Z axis, i.e. h = atan2(fx, fz) with f = q * (0, 0, 1).
 *
 * Robust for a tilted pelvis: the projection is used while its horizontal length is at least
 * HEADING_MIN_PROJECTION (a tilt below about 87 degrees); past that (the forward axis points almost
 * straight up or down, e.g. lying face down) the projection is numerically meaningless, and the
 * heading falls back to the twist of q about +Y (the swing-twist decomposition, atan2 of (y, w)),
 * which is exact for any tilt about a horizontal axis.
 */
export const HEADING_MIN_PROJECTION = 0.05;

export function headingOf(q: ArrayLike<number>, o: number): number {
  const x = q[o]!;
  const y = q[o + 1]!;
  const z = q[o + 2]!;
  const w = q[o + 3]!;
  // Third column of the rotation matrix: the image of +Z.
  const fx = 2 * (x * z + w * y);
  const fz = 1 - 2 * (x * x + y * y);
  if (fx * fx + fz * fz >= HEADING_MIN_PROJECTION * HEADING_MIN_PROJECTION) return datan2(fx, fz);
  return 2 * datan2(y, w);
}

/**
 * Writes slerp(a, b, t) into out at oo, taking the shorter arc (b is negated when a . b < 0) and
 * normalising the result. a, b and out may alias.
 */
export function slerpInto(
  a: ArrayLike<number>,
  ao: number,
  b: ArrayLike<number>,
  bo: number,
  t: number,
  out: Float32Array | Float64Array,
  oo: number,
): void {
  const ax = a[ao]!;
  const ay = a[ao + 1]!;
  const az = a[ao + 2]!;
  const aw = a[ao + 3]!;
  let bx = b[bo]!;
  let by = b[bo + 1]!;
  let bz = b[bo + 2]!;
  let bw = b[bo + 3]!;
  let d = ax * bx + ay * by + az * bz + aw * bw;
  if (d < 0) {
    d = -d;
    bx = -bx;
    by = -by;
    bz = -bz;
    bw = -bw;
  }
  let s0: number;
  let s1: number;
  if (d > 0.9995) {
    // Nearly parallel: linear interpolation is accurate and avoids dividing by sin(~0).
    s0 = 1 - t;
    s1 = t;
  } else {
    const th = dacos(d);
    const sn = dsin(th);
    s0 = dsin((1 - t) * th) / sn;
    s1 = dsin(t * th) / sn;
  }
  let x = s0 * ax + s1 * bx;
  let y = s0 * ay + s1 * by;
  let z = s0 * az + s1 * bz;
  let w = s0 * aw + s1 * bw;
  const n = 1 / Math.sqrt(x * x + y * y + z * z + w * w);
  x *= n;
  y *= n;
  z *= n;
  w *= n;
  out[oo] = x;
  out[oo + 1] = y;
  out[oo + 2] = z;
  out[oo + 3] = w;
}

/**
 * Geodesic angle between the rotations of two unit quaternions given their dot product:
 * 2 acos(|d|), in [0, pi] radians. q and -q are the same rotation, hence |d|. This is a metric on
 * rotations (the angle of the relative rotation), which the search's bounds rely on. The search's
 * kernel (window.ts) computes the same angle with a polynomial acos, within 4.4e-8 rad.
 */
export function angleFromDot(d: number): number {
  const a = d < 0 ? -d : d;
  return a >= 1 ? 0 : 2 * dacos(a);
}
