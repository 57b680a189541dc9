/**
 * Deterministic elementary functions: sin, cos, atan2, acos, asin and exp built from +, -, *, /
 * and sqrt alone, which IEEE 754 makes exact (correctly rounded) on every engine. Math.sin and its
 * kin are not: their last bits differ between JavaScript engines (Node 20 and the Chromium the
 * browser suite drives disagree on some of 20,000 random arguments for every one of them), and a
 * response must come out the same, to the bit, in Node and in the page. Every call in src/core
 * that feeds a response's frames uses these instead.
 *
 * Accuracy: within a few units in the last place of the true value over the arguments Burst uses
 * (angles up to thousands of radians; the reduction is exact to about 1e5 rad and degrades
 * gracefully beyond). Speed: a few times Math's, which matters nowhere in Burst's profiles.
 */

// pi / 2 as a head with 22 trailing zero bits (so k * PIO2_HI is exact for |k| < 2^22) and the
// rest, rounded (digits of pi / 2).
const PIO2_HI = 1.5707963267341256;
const PIO2_LO = 6.077100506506192e-11;
const TWO_OVER_PI = 0.6366197723675814;
const PI = 3.141592653589793;
const PIO2 = 1.5707963267948966;
const PIO4 = 0.7853981633974483;
const LN2_HI = 0.6931471803691238;
const LN2_LO = 1.9082149292705877e-10;
const INV_LN2 = 1.4426950408889634;

/** Rounds to the nearest integer, halves away from zero, exactly (for |x| < 2^52). */
function roundHalfAway(x: number): number {
  return x < 0 ? -Math.floor(0.5 - x) : Math.floor(x + 0.5);
}

/** sin(r) for |r| <= pi / 4: its Taylor series to r^19 (the next term is below 1e-20 r). */
function sinKernel(r: number): number {
  const z = r * r;
  return r + r * z * (-1 / 6 + z * (1 / 120 + z * (-1 / 5040 + z * (1 / 362880 + z * (-1 / 39916800 + z * (1 / 6227020800 +
    z * (-1 / 1307674368000 + z * (1 / 355687428096000 + z * (-1 / 121645100408832000)))))))));
}

/** cos(r) for |r| <= pi / 4: its Taylor series to r^20. */
function cosKernel(r: number): number {
  const z = r * r;
  return 1 + z * (-1 / 2 + z * (1 / 24 + z * (-1 / 720 + z * (1 / 40320 + z * (-1 / 3628800 + z * (1 / 479001600 +
    z * (-1 / 87178291200 + z * (1 / 20922789888000 + z * (-1 / 6402373705728000 + z * (1 / 2432902008176640000))))))))));
}

/** x = k pi / 2 + r with |r| <= pi / 4 (about); returns r and writes k mod 4 into _quadrant. */
let _quadrant = 0;
function reduce(x: number): number {
  if (Math.abs(x) <= PIO4) {
    _quadrant = 0;
    return x;
  }
  const k = roundHalfAway(x * TWO_OVER_PI);
  _quadrant = ((k % 4) + 4) % 4;
  return (x - k * PIO2_HI) - k * PIO2_LO;
}

/** sin(x), deterministic across engines. */
export function dsin(x: number): number {
  if (x === 0) return x; // keeps -0
  if (!Number.isFinite(x)) return NaN;
  const r = reduce(x);
  switch (_quadrant) {
    case 0: return sinKernel(r);
    case 1: return cosKernel(r);
    case 2: return -sinKernel(r);
    default: return -cosKernel(r);
  }
}

/** cos(x), deterministic across engines. */
export function dcos(x: number): number {
  if (!Number.isFinite(x)) return NaN;
  const r = reduce(x);
  switch (_quadrant) {
    case 0: return cosKernel(r);
    case 1: return -sinKernel(r);
    case 2: return -cosKernel(r);
    default: return sinKernel(r);
  }
}

/** atan(t) for 0 <= t <= 1: two argument halvings (t / (1 + sqrt(1 + t^2))) to t <= 0.2, then the series. */
function atanUnit(t: number): number {
  let u = t / (1 + Math.sqrt(1 + t * t));
  u = u / (1 + Math.sqrt(1 + u * u));
  // |u| <= tan(pi / 16) < 0.2: the series to u^31 leaves under 1e-23.
  const z = u * u;
  let s = 0;
  for (let n = 15; n >= 1; n--) s = (n % 2 === 0 ? 1 : -1) / (2 * n + 1) + z * s;
  // s now holds sum_{n>=1} (-1)^n z^(n-1) / (2n + 1); atan(u) = u + u z s.
  return 4 * (u + u * z * s);
}

/** atan2(y, x), deterministic across engines (the signs and infinities as Math.atan2 for finite input). */
export function datan2(y: number, x: number): number {
  if (Number.isNaN(x) || Number.isNaN(y)) return NaN;
  if (y === 0) return x > 0 || Object.is(x, 0) ? y : Object.is(y, -0) ? -PI : PI;
  if (x === 0) return y > 0 ? PIO2 : -PIO2;
  const ax = Math.abs(x), ay = Math.abs(y);
  let a = ay <= ax ? atanUnit(ay / ax) : PIO2 - atanUnit(ax / ay);
  if (x < 0) a = PI - a;
  return y < 0 ? -a : a;
}

/** acos(x) for x in [-1, 1] (NaN outside), deterministic across engines. */
export function dacos(x: number): number {
  if (!(x >= -1 && x <= 1)) return NaN;
  return datan2(Math.sqrt((1 - x) * (1 + x)), x);
}

/** asin(x) for x in [-1, 1] (NaN outside), deterministic across engines. */
export function dasin(x: number): number {
  if (!(x >= -1 && x <= 1)) return NaN;
  return datan2(x, Math.sqrt((1 - x) * (1 + x)));
}

const _pow2 = new DataView(new ArrayBuffer(8));

/** 2^k for a whole k in [-1022, 1023], exactly, from its bits. */
function pow2(k: number): number {
  _pow2.setUint32(0, (k + 1023) << 20);
  _pow2.setUint32(4, 0);
  return _pow2.getFloat64(0);
}

/** exp(x), deterministic across engines (0 below -708, Infinity above 709). */
export function dexp(x: number): number {
  if (Number.isNaN(x)) return NaN;
  if (x > 709) return Infinity;
  if (x < -708) return 0;
  const k = roundHalfAway(x * INV_LN2);
  const r = (x - k * LN2_HI) - k * LN2_LO;
  // |r| <= ln 2 / 2: the series to r^17 leaves under 1e-19.
  let s = 1;
  for (let n = 17; n >= 1; n--) s = 1 + (r / n) * s;
  return s * pow2(k);
}
