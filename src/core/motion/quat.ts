/**
 * Quaternion and vector helpers over flat arrays with offsets, allocation-free.
 *
 * Quaternions are (x, y, z, w) at a[o..o+3], unit length where a rotation is meant; vectors are
 * (x, y, z). Every function writes into `out` at `oo` and returns nothing; `out` may alias an input
 * (each function reads all of its inputs before writing). Arrays are Float32Array, Float64Array or
 * number[] (the ArrayLike type below).
 */
import { dacos, datan2, dcos, dsin } from './dmath.ts';

export type Num = Float32Array | Float64Array | number[];

/** out = a * b (apply b, then a). */
export function quatMul(a: Num, ao: number, b: Num, bo: number, out: Num, oo: number): void {
  const ax = a[ao]!, ay = a[ao + 1]!, az = a[ao + 2]!, aw = a[ao + 3]!;
  const bx = b[bo]!, by = b[bo + 1]!, bz = b[bo + 2]!, bw = b[bo + 3]!;
  out[oo] = aw * bx + ax * bw + ay * bz - az * by;
  out[oo + 1] = aw * by - ax * bz + ay * bw + az * bx;
  out[oo + 2] = aw * bz + ax * by - ay * bx + az * bw;
  out[oo + 3] = aw * bw - ax * bx - ay * by - az * bz;
}

/** out = conj(a) * b, the rotation from a to b expressed in a's frame. */
export function quatMulConjA(a: Num, ao: number, b: Num, bo: number, out: Num, oo: number): void {
  const ax = -a[ao]!, ay = -a[ao + 1]!, az = -a[ao + 2]!, aw = a[ao + 3]!;
  const bx = b[bo]!, by = b[bo + 1]!, bz = b[bo + 2]!, bw = b[bo + 3]!;
  out[oo] = aw * bx + ax * bw + ay * bz - az * by;
  out[oo + 1] = aw * by - ax * bz + ay * bw + az * bx;
  out[oo + 2] = aw * bz + ax * by - ay * bx + az * bw;
  out[oo + 3] = aw * bw - ax * bx - ay * by - az * bz;
}

/** out = a * conj(b). */
export function quatMulConjB(a: Num, ao: number, b: Num, bo: number, out: Num, oo: number): void {
  const ax = a[ao]!, ay = a[ao + 1]!, az = a[ao + 2]!, aw = a[ao + 3]!;
  const bx = -b[bo]!, by = -b[bo + 1]!, bz = -b[bo + 2]!, bw = b[bo + 3]!;
  out[oo] = aw * bx + ax * bw + ay * bz - az * by;
  out[oo + 1] = aw * by - ax * bz + ay * bw + az * bx;
  out[oo + 2] = aw * bz + ax * by - ay * bx + az * bw;
  out[oo + 3] = aw * bw - ax * bx - ay * by - az * bz;
}

/** Normalises q in place at o; a zero quaternion becomes the identity. */
export function quatNormalize(q: Num, o: number): void {
  const x = q[o]!, y = q[o + 1]!, z = q[o + 2]!, w = q[o + 3]!;
  const n = Math.sqrt(x * x + y * y + z * z + w * w);
  if (n === 0) {
    q[o] = 0; q[o + 1] = 0; q[o + 2] = 0; q[o + 3] = 1;
    return;
  }
  const s = 1 / n;
  q[o] = x * s; q[o + 1] = y * s; q[o + 2] = z * s; q[o + 3] = w * s;
}

/** out = q rotating v (a vector at vo). */
export function quatRotate(q: Num, qo: number, v: Num, vo: number, out: Num, oo: number): void {
  const qx = q[qo]!, qy = q[qo + 1]!, qz = q[qo + 2]!, qw = q[qo + 3]!;
  const vx = v[vo]!, vy = v[vo + 1]!, vz = v[vo + 2]!;
  // t = 2 (q.xyz x v); v' = v + w t + q.xyz x t
  const tx = 2 * (qy * vz - qz * vy);
  const ty = 2 * (qz * vx - qx * vz);
  const tz = 2 * (qx * vy - qy * vx);
  out[oo] = vx + qw * tx + (qy * tz - qz * ty);
  out[oo + 1] = vy + qw * ty + (qz * tx - qx * tz);
  out[oo + 2] = vz + qw * tz + (qx * ty - qy * tx);
}

/**
 * out = slerp(a, b, t), taking the shorter arc (b is negated when a . b < 0), normalised. Falls back
 * to normalised linear interpolation when the quaternions are nearly equal.
 */
export function quatSlerp(a: Num, ao: number, b: Num, bo: number, t: number, out: Num, oo: number): void {
  const s = a[ao]! * b[bo]! + a[ao + 1]! * b[bo + 1]! + a[ao + 2]! * b[bo + 2]! + a[ao + 3]! * b[bo + 3]! < 0 ? -1 : 1;
  slerpSigned(a, ao, b, bo, s, t, out, oo);
}

/**
 * out = slerp(a, b, t) along the arc a and b define as given, without the shorter-arc flip of
 * quatSlerp: over a sequence whose quaternions were made hemisphere-continuous and sign-aligned,
 * this keeps one consistent arc where quatSlerp would jump between the two arcs frame to frame.
 * Normalised; nlerp when the quaternions are nearly equal; for exactly opposite ones (a rotation
 * of 2 pi apart, the same rotation) it returns a.
 */
export function quatSlerpArc(a: Num, ao: number, b: Num, bo: number, t: number, out: Num, oo: number): void {
  slerpSigned(a, ao, b, bo, 1, t, out, oo);
}

/** slerp from a to sign * b (sign +-1), normalised, as quatSlerp and quatSlerpArc describe. */
function slerpSigned(a: Num, ao: number, b: Num, bo: number, sign: number, t: number, out: Num, oo: number): void {
  const ax = a[ao]!, ay = a[ao + 1]!, az = a[ao + 2]!, aw = a[ao + 3]!;
  const bx = sign * b[bo]!, by = sign * b[bo + 1]!, bz = sign * b[bo + 2]!, bw = sign * b[bo + 3]!;
  const d = Math.max(-1, Math.min(1, ax * bx + ay * by + az * bz + aw * bw));
  let s0: number, s1: number;
  if (d > 0.9995) {
    s0 = 1 - t;
    s1 = t;
  } else if (d < -0.999999) {
    s0 = 1;
    s1 = 0;
  } else {
    const th = dacos(d);
    const sn = dsin(th);
    s0 = dsin((1 - t) * th) / sn;
    s1 = dsin(t * th) / sn;
  }
  out[oo] = s0 * ax + s1 * bx;
  out[oo + 1] = s0 * ay + s1 * by;
  out[oo + 2] = s0 * az + s1 * bz;
  out[oo + 3] = s0 * aw + s1 * bw;
  quatNormalize(out, oo);
}

/** out = the quaternion for a rotation of `angle` radians about the unit axis (ax, ay, az). */
export function quatFromAxisAngle(ax: number, ay: number, az: number, angle: number, out: Num, oo: number): void {
  const s = dsin(angle / 2);
  out[oo] = ax * s;
  out[oo + 1] = ay * s;
  out[oo + 2] = az * s;
  out[oo + 3] = dcos(angle / 2);
}

/**
 * out = the rotation vector (axis * angle, radians, angle in [0, pi]) of q: the logarithm map used
 * for angular velocities. q and -q give the same vector.
 */
export function quatToRotationVector(q: Num, qo: number, out: Num, oo: number): void {
  let x = q[qo]!, y = q[qo + 1]!, z = q[qo + 2]!, w = q[qo + 3]!;
  if (w < 0) {
    x = -x; y = -y; z = -z; w = -w;
  }
  const s = Math.sqrt(x * x + y * y + z * z);
  // 2 atan2(s, w) / s, with its limit 2 / w (w ~ 1) for tiny rotations.
  const k = s < 1e-9 ? 2 / w : (2 * datan2(s, w)) / s;
  out[oo] = x * k;
  out[oo + 1] = y * k;
  out[oo + 2] = z * k;
}

/**
 * The rotation angle (radians, 0..pi) between unit quaternions a and b, accurate for tiny angles too
 * (from the relative rotation's vector part, not the acos of a dot product).
 */
export function quatAngleBetween(a: Num, ao: number, b: Num, bo: number): number {
  const ax = a[ao]!, ay = a[ao + 1]!, az = a[ao + 2]!, aw = a[ao + 3]!;
  const bx = b[bo]!, by = b[bo + 1]!, bz = b[bo + 2]!, bw = b[bo + 3]!;
  // conj(a) * b
  const x = aw * bx - ax * bw - ay * bz + az * by;
  const y = aw * by + ax * bz - ay * bw - az * bx;
  const z = aw * bz - ax * by + ay * bx - az * bw;
  const w = aw * bw + ax * bx + ay * by + az * bz;
  return 2 * datan2(Math.hypot(x, y, z), Math.abs(w));
}

/**
 * out = the shortest-arc rotation taking unit vector a (at ao) to unit vector b (at bo). For
 * opposite vectors it turns by pi about an axis perpendicular to a.
 */
export function quatFromUnitVectors(a: Num, ao: number, b: Num, bo: number, out: Num, oo: number): void {
  const ax = a[ao]!, ay = a[ao + 1]!, az = a[ao + 2]!;
  const bx = b[bo]!, by = b[bo + 1]!, bz = b[bo + 2]!;
  const d = ax * bx + ay * by + az * bz;
  if (d < -1 + 1e-12) {
    // Any perpendicular axis: cross with the world axis least aligned with a.
    let px: number, py: number, pz: number;
    if (Math.abs(ax) < 0.9) { px = 0; py = -az; pz = ay; } else { px = az; py = 0; pz = -ax; }
    const n = Math.hypot(px, py, pz);
    out[oo] = px / n; out[oo + 1] = py / n; out[oo + 2] = pz / n; out[oo + 3] = 0;
    return;
  }
  out[oo] = ay * bz - az * by;
  out[oo + 1] = az * bx - ax * bz;
  out[oo + 2] = ax * by - ay * bx;
  out[oo + 3] = 1 + d;
  quatNormalize(out, oo);
}

/**
 * out = the quaternion of the rotation matrix whose columns are the unit vectors x, y, z (each 3
 * floats at xo, yo, zo): the rotation taking the world axes to them. The columns must be orthonormal
 * and right-handed.
 */
export function quatFromBasis(x: Num, xo: number, y: Num, yo: number, z: Num, zo: number, out: Num, oo: number): void {
  const m00 = x[xo]!, m10 = x[xo + 1]!, m20 = x[xo + 2]!;
  const m01 = y[yo]!, m11 = y[yo + 1]!, m21 = y[yo + 2]!;
  const m02 = z[zo]!, m12 = z[zo + 1]!, m22 = z[zo + 2]!;
  const tr = m00 + m11 + m22;
  let qx: number, qy: number, qz: number, qw: number;
  if (tr > 0) {
    const s = 0.5 / Math.sqrt(tr + 1);
    qw = 0.25 / s; qx = (m21 - m12) * s; qy = (m02 - m20) * s; qz = (m10 - m01) * s;
  } else if (m00 > m11 && m00 > m22) {
    const s = 2 * Math.sqrt(1 + m00 - m11 - m22);
    qw = (m21 - m12) / s; qx = 0.25 * s; qy = (m01 + m10) / s; qz = (m02 + m20) / s;
  } else if (m11 > m22) {
    const s = 2 * Math.sqrt(1 + m11 - m00 - m22);
    qw = (m02 - m20) / s; qx = (m01 + m10) / s; qy = 0.25 * s; qz = (m12 + m21) / s;
  } else {
    const s = 2 * Math.sqrt(1 + m22 - m00 - m11);
    qw = (m10 - m01) / s; qx = (m02 + m20) / s; qy = (m12 + m21) / s; qz = 0.25 * s;
  }
  out[oo] = qx; out[oo + 1] = qy; out[oo + 2] = qz; out[oo + 3] = qw;
  quatNormalize(out, oo);
}

/** out = conj(q): the inverse rotation of a unit quaternion. */
export function quatConjugate(q: Num, qo: number, out: Num, oo: number): void {
  out[oo] = -q[qo]!;
  out[oo + 1] = -q[qo + 1]!;
  out[oo + 2] = -q[qo + 2]!;
  out[oo + 3] = q[qo + 3]!;
}
