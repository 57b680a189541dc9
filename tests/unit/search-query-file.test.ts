/** The recorded-query file (query-file.ts): a round trip keeps every float and field; bad files fail clearly. */
import { describe, expect, it } from 'vitest';
import { decodeQueries, encodeQueries } from '../../src/core/search/query-file.ts';
import type { RecordedQuery } from '../../src/core/search/query-file.ts';
import { rng } from './search.fixture.ts';

function sample(): RecordedQuery[] {
  const r = rng(3);
  return [2, 5].map((frames, i) => ({
    label: `q${i} ü`,
    query: {
      bodies: Float32Array.from({ length: frames * 112 }, () => r() * 4 - 2), rate: 30 + 30 * i, contactEndTime: 0.1 + r() / 7,
      ...(i === 1 ? { reach: { reach: [0.1 + r(), -r()] as [number, number], weight: 20, tolerance: 0.25 } } : {}),
    },
    options: i === 0 ? {} : { latest: 0.8, alternatives: 2 },
  }));
}

describe('recorded search queries', () => {
  it('round-trips bodies, rates, contact ends, options and labels exactly', () => {
    const q = sample();
    const back = decodeQueries(encodeQueries(q));
    expect(back.length).toBe(2);
    for (let i = 0; i < 2; i++) {
      expect(back[i]!.label).toBe(q[i]!.label);
      expect(back[i]!.query.rate).toBe(q[i]!.query.rate);
      expect(back[i]!.query.contactEndTime).toBe(q[i]!.query.contactEndTime);
      expect(back[i]!.options).toEqual(q[i]!.options);
      expect(back[i]!.query.bodies).toEqual(q[i]!.query.bodies);
      expect(back[i]!.query.reach).toEqual(q[i]!.query.reach);
    }
    expect(back[0]!.query.reach).toBeUndefined();
    expect(back[1]!.query.reach!.weight).toBe(20);
  });

  it('rejects a malformed reach target, naming the query and the field', () => {
    const bytes = encodeQueries(sample());
    // The header is ASCII JSON from byte 8: edit it in place, the same length.
    const swap = (from: string, to: string) => {
      const b = bytes.slice();
      const head = Buffer.from(b).indexOf(from, 8, 'latin1');
      expect(head).toBeGreaterThan(8);
      b.set(new TextEncoder().encode(to.padEnd(from.length, ' ')), head);
      return b;
    };
    expect(() => decodeQueries(swap('"weight":20', '"weight":-1'))).toThrow('Burst.SearchQueries: query 1: reach.weight must be a number >= 0, got -1');
  });

  it('rejects a wrong magic, a truncated body and trailing bytes, saying where', () => {
    const bytes = encodeQueries(sample());
    const bad = bytes.slice();
    bad[0] = 0x58;
    expect(() => decodeQueries(bad)).toThrow('Burst.SearchQueries: byte 0: expected the magic "BSQ1", got "XSQ1"');
    expect(() => decodeQueries(bytes.subarray(0, bytes.length - 4))).toThrow(/Burst\.SearchQueries: query 1: byte \d+: 5 frames need 2240 bytes, only 2236 left/);
    const long = new Uint8Array(bytes.length + 4);
    long.set(bytes);
    expect(() => decodeQueries(long)).toThrow(`Burst.SearchQueries: byte ${bytes.length}: 4 bytes left after the last query`);
    expect(() => encodeQueries([{ label: 'x', query: { bodies: new Float32Array(5), rate: 30, contactEndTime: 0 }, options: {} }])).toThrow(
      'Burst.SearchQueries: query 0 "x": bodies: expected a whole number of 112-float frames, got 5 floats',
    );
  });
});
