/**
 * Euler angles in any of the six Tait-Bryan orders, as BVH writes them: "ZXY" means the rotation
 * Rz(a) Rx(b) Ry(c) (matrices multiplied in the listed order, acting on column vectors), the order
 * of a joint's rotation CHANNELS. Angles in radians; quaternions (x, y, z, w).
 */
import type { Num } from './quat.ts';
import { dasin, datan2, dcos, dsin } from './dmath.ts';

const AXIS: Record<string, number> = { X: 0, Y: 1, Z: 2 };

/** Parses an order like "ZXY" into axis indices; throws on anything but a permutation of X, Y, Z. */
export function eulerOrder(order: string): [number, number, number] {
  const a = [...order.toUpperCase()].map((c) => AXIS[c]);
  if (a.length !== 3 || a.some((x) => x === undefined) || new Set(a).size !== 3) {
    throw new Error(`Burst.BVH: rotation order "${order}": expected a permutation of X, Y and Z`);
  }
  return a as [number, number, number];
}

/** out = the quaternion of R_i(a) R_j(b) R_k(c) for axes [i, j, k]. */
export function eulerToQuat(axes: readonly number[], a: number, b: number, c: number, out: Num, oo: number): void {
  let x = 0, y = 0, z = 0, w = 1;
  const angles = [a, b, c];
  for (let n = 0; n < 3; n++) {
    const h = angles[n]! / 2;
    const s = dsin(h), cw = dcos(h);
    const ax = axes[n]!;
    // q = q * (axis rotation)
    const bx = ax === 0 ? s : 0, by = ax === 1 ? s : 0, bz = ax === 2 ? s : 0;
    const nx = w * bx + x * cw + y * bz - z * by;
    const ny = w * by - x * bz + y * cw + z * bx;
    const nz = w * bz + x * by - y * bx + z * cw;
    const nw = w * cw - x * bx - y * by - z * bz;
    x = nx; y = ny; z = nz; w = nw;
  }
  out[oo] = x; out[oo + 1] = y; out[oo + 2] = z; out[oo + 3] = w;
}

const _m = new Float64Array(9);

function matrixOf(q: Num, o: number, m: Float64Array): void {
  const x = q[o]!, y = q[o + 1]!, z = q[o + 2]!, w = q[o + 3]!;
  m[0] = 1 - 2 * (y * y + z * z); m[1] = 2 * (x * y - z * w); m[2] = 2 * (x * z + y * w);
  m[3] = 2 * (x * y + z * w); m[4] = 1 - 2 * (x * x + z * z); m[5] = 2 * (y * z - x * w);
  m[6] = 2 * (x * z - y * w); m[7] = 2 * (y * z + x * w); m[8] = 1 - 2 * (x * x + y * y);
}

/**
 * Writes the angles (a, b, c) with R_i(a) R_j(b) R_k(c) = q into out[oo..oo+2], b in [-pi/2, pi/2].
 * At gimbal lock (|b| = pi/2) c is set to 0.
 */
export function quatToEuler(q: Num, qo: number, axes: readonly number[], out: Num, oo: number): void {
  const m = _m;
  matrixOf(q, qo, m);
  const i = axes[0]!, j = axes[1]!, k = axes[2]!;
  // +1 for cyclic orders (XYZ, YZX, ZXY), -1 for the others.
  const s = (j - i + 3) % 3 === 1 ? 1 : -1;
  const sb = Math.max(-1, Math.min(1, s * m[3 * i + k]!));
  const b = dasin(sb);
  let a: number, c: number;
  if (Math.abs(sb) < 1 - 1e-9) {
    a = datan2(-s * m[3 * j + k]!, m[3 * k + k]!);
    c = datan2(-s * m[3 * i + j]!, m[3 * i + i]!);
  } else {
    // c = 0, so R_i(a) = M R_j(b)^T, whose column j is M's column j (R_j leaves e_j fixed); in
    // R_i(a) that column is (cos a) e_j + s (sin a) e_k.
    c = 0;
    a = datan2(s * m[3 * k + j]!, m[3 * j + j]!);
  }
  out[oo] = a;
  out[oo + 1] = b;
  out[oo + 2] = c;
}
