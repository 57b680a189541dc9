/**
 * The deterministic elementary functions against Math's (which may differ from them in the last
 * bits, and between engines): equal to within a few units in the last place, special values alike.
 */
import { expect, test } from 'vitest';
import { dacos, dasin, datan2, dcos, dexp, dsin } from '../../src/core/motion/dmath.ts';
import { rng } from './search.fixture.ts';

const close = (a: number, b: number, scale = 1) => Math.abs(a - b) <= 1e-15 * Math.max(scale, Math.abs(b));

test('sin and cos agree with Math within a few ulp, from tiny angles to thousands of radians', () => {
  const r = rng(5);
  let worst = 0;
  for (let i = 0; i < 50000; i++) {
    const x = (r() - 0.5) * (i % 3 === 0 ? 2e-3 : i % 3 === 1 ? 20 : 6000);
    worst = Math.max(worst, Math.abs(dsin(x) - Math.sin(x)), Math.abs(dcos(x) - Math.cos(x)));
    expect(close(dsin(x), Math.sin(x)), `sin ${x}`).toBe(true);
    expect(close(dcos(x), Math.cos(x)), `cos ${x}`).toBe(true);
  }
  expect(worst).toBeLessThan(1e-15);
  expect(dsin(0)).toBe(0);
  expect(Object.is(dsin(-0), -0)).toBe(true);
  expect(dcos(0)).toBe(1);
  expect(dsin(NaN)).toBeNaN();
  expect(dcos(Infinity)).toBeNaN();
});

test('atan2, acos and asin agree with Math within a few ulp, with its signs at the axes', () => {
  const r = rng(9);
  for (let i = 0; i < 50000; i++) {
    const y = (r() - 0.5) * 10 ** (r() * 6 - 3), x = (r() - 0.5) * 10 ** (r() * 6 - 3);
    expect(close(datan2(y, x), Math.atan2(y, x), 1), `atan2 ${y} ${x}`).toBe(true);
    const c = r() * 2 - 1;
    expect(close(dacos(c), Math.acos(c), 1), `acos ${c}`).toBe(true);
    expect(close(dasin(c), Math.asin(c), 1), `asin ${c}`).toBe(true);
  }
  for (const [y, x] of [[0, 1], [0, -1], [1, 0], [-1, 0], [-0, -1], [0, 0], [-0, 0], [-0, 1]] as const) {
    expect(datan2(y, x), `${y} ${x}`).toBe(Math.atan2(y, x));
  }
  expect(dacos(1)).toBe(0);
  expect(dacos(-1)).toBe(Math.PI);
  expect(dacos(1.0000001)).toBeNaN();
});

test('exp agrees with Math within a few ulp, and under- and overflows as it does', () => {
  const r = rng(13);
  for (let i = 0; i < 50000; i++) {
    const x = (r() - 0.5) * 1400;
    expect(Math.abs(dexp(x) - Math.exp(x)) <= 1e-15 * Math.exp(x), `exp ${x}`).toBe(true);
  }
  expect(dexp(0)).toBe(1);
  expect(dexp(800)).toBe(Infinity);
  expect(dexp(-800)).toBe(0);
});
