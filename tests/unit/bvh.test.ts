import { describe, expect, it } from 'vitest';
import { parseBvh, parseNumber, X_ROTATION, Y_POSITION, Z_ROTATION } from '../../src/core/motion/bvh-parse.ts';
import { detectBvhUnits } from '../../src/core/motion/bvh-retarget.ts';

const LINES = [
  'HIERARCHY', // 1
  'ROOT A', // 2
  '{', // 3
  '  OFFSET 0 0 0', // 4
  '  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation', // 5
  '  JOINT B', // 6
  '  {', // 7
  '    OFFSET 0 10 0', // 8
  '    CHANNELS 3 Xrotation Yrotation Zrotation', // 9
  '    End Site', // 10
  '    {', // 11
  '      OFFSET 0 5 0', // 12
  '    }', // 13
  '  }', // 14
  '}', // 15
  'MOTION', // 16
  'Frames: 2', // 17
  'Frame Time: 0.0333333', // 18
  '0 90 0 0 0 0 10 20 30', // 19
  '1 91.5 -2e-1 0 0 0 11 21 31', // 20
];
const text = (lines: string[], eol = '\n') => lines.join(eol) + eol;
const edit = (line: number, to: string | null) => {
  const l = LINES.slice();
  if (to === null) l.splice(line - 1, 1);
  else l[line - 1] = to;
  return l;
};

describe('parseBvh', () => {
  it('reads the hierarchy, channels, End Site and motion', () => {
    const b = parseBvh(text(LINES), 'a.bvh');
    expect(b.joints.map((j) => [j.name, j.parent, j.channelStart, j.channels.length])).toEqual([['A', -1, 0, 6], ['B', 0, 6, 3]]);
    expect(b.joints[0]!.channels[1]).toBe(Y_POSITION);
    expect(Array.from(b.joints[1]!.channels)).toEqual([X_ROTATION, X_ROTATION + 1, Z_ROTATION]);
    expect(b.joints[1]!.offset).toEqual([0, 10, 0]);
    expect(b.joints[1]!.endSite).toEqual([0, 5, 0]);
    expect(b.frameCount).toBe(2);
    expect(b.frameTime).toBeCloseTo(0.0333333, 9);
    expect(Array.from(b.motion)).toEqual([0, 90, 0, 0, 0, 0, 10, 20, 30, 1, 91.5, Math.fround(-0.2), 0, 0, 0, 11, 21, 31]);
  });

  it('reads CRLF line ends, tabs, blank trailing lines and a byte-order mark the same way', () => {
    const a = parseBvh(text(LINES), 'a.bvh');
    const b = parseBvh('\ufeff' + text(LINES.map((l) => l.replaceAll('  ', '\t')), '\r\n') + '\r\n\r\n', 'b.bvh');
    expect(b.motion).toEqual(a.motion);
    expect(b.joints.map((j) => j.name)).toEqual(['A', 'B']);
  });

  it('parses numbers exactly as Number() does', () => {
    for (const s of ['0', '-0.5', '+3', '1e3', '1.25E-2', '-7.000001', '123.456789012', '1e-30', '0.000000123456', '-1234.5678e+2']) {
      expect(parseNumber(s, 0, s.length)).toBe(Number(s));
    }
    for (const s of ['abc', '1.2.3', '-', '1e', 'nan', 'NaN', 'inf', '--1', '1,5']) expect(parseNumber(s, 0, s.length)).toBeNaN();
  });

  it('reads tens of thousands of frames', () => {
    const frames = 30000;
    const rows: string[] = [];
    for (let f = 0; f < frames; f++) rows.push(`${f * 0.01} 90 0 ${f % 360} 0 0 1.5e1 ${-f % 90} 0`);
    const b = parseBvh(text([...LINES.slice(0, 16), `Frames: ${frames}`, 'Frame Time: 0.008333', ...rows]), 'long.bvh');
    expect(b.frameCount).toBe(frames);
    expect(b.motion[(frames - 1) * 9]).toBeCloseTo((frames - 1) * 0.01, 3);
    expect(b.motion[(frames - 1) * 9 + 6]).toBe(15);
    expect(b.motion[(frames - 1) * 9 + 3]).toBe((frames - 1) % 360);
  });

  describe('refuses malformed files with the line and what was expected', () => {
    const err = (lines: string[] | string) => () => parseBvh(typeof lines === 'string' ? lines : text(lines), 'bad.bvh');

    it('truncated motion', () => {
      // Fewer rows than declared: the rows decide (issue 11), with a warning naming the header's line.
      const fewer = parseBvh(text(edit(17, 'Frames: 3')), 'bad.bvh');
      expect(fewer.frameCount).toBe(2);
      expect(fewer.warnings).toEqual(['Burst.BVH: bad.bvh: line 17: "Frames:" declares 3 frames, the motion has 2 rows; read 2']);
      // Cut mid-line, without a final line end: the short line is the error.
      expect(err(text(LINES).slice(0, -8))).toThrow('Burst.BVH: bad.bvh: line 20: truncated motion: frame 2 of 2 ends after 7 of 9 values');
    });

    it('a line with the wrong number of values', () => {
      expect(err(edit(19, '0 90 0 0 0 0 10 20'))).toThrow('Burst.BVH: bad.bvh: line 19: expected 9 values, got 8');
      expect(err(edit(20, '1 91 0 0 0 0 11 21 31 4'))).toThrow('Burst.BVH: bad.bvh: line 20: expected 9 values, got more ("4" is value 10)');
    });

    it('an unknown channel', () => {
      expect(err(edit(9, '    CHANNELS 3 Xrotation Wrotation Zrotation'))).toThrow(
        'Burst.BVH: bad.bvh: line 9: unknown channel "Wrotation" (expected one of Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation)',
      );
    });

    it('a channel count that does not match the names', () => {
      expect(err(edit(9, '    CHANNELS 6 Xrotation Yrotation Zrotation'))).toThrow('Burst.BVH: bad.bvh: line 10: joint "B": expected 6 channel names, got 3');
    });

    it('a joint without channels', () => {
      expect(err(edit(9, null))).toThrow('Burst.BVH: bad.bvh: line 9: joint "B" has no CHANNELS (expected "CHANNELS" after its OFFSET, got "End")');
    });

    it('NaN and other non-numbers', () => {
      expect(err(edit(20, '1 91 nan 0 0 0 11 21 31'))).toThrow('Burst.BVH: bad.bvh: line 20: value 3: expected a finite number, got "nan"');
      expect(err(edit(19, '0 90 0 0 0 0 10 20 -1.#IND'))).toThrow('Burst.BVH: bad.bvh: line 19: value 9: expected a finite number, got "-1.#IND"');
      expect(err(edit(8, '    OFFSET 0 NaN 0'))).toThrow('Burst.BVH: bad.bvh: line 8: expected OFFSET y (a finite number), got "NaN"');
    });

    it('more frames than declared, a missing MOTION, an unclosed joint', () => {
      const more = parseBvh(text(edit(17, 'Frames: 1')), 'bad.bvh');
      expect([more.frameCount, more.motion.length]).toEqual([2, 18]);
      expect(more.warnings[0]).toBe('Burst.BVH: bad.bvh: line 17: "Frames:" declares 1 frames, the motion has 2 rows; read 2');
      expect(err(LINES.slice(0, 15))).toThrow('Burst.BVH: bad.bvh: line 16: unexpected end of file: expected "MOTION"');
      expect(err(LINES.slice(0, 13))).toThrow('joint "B" (line 6) is not closed with "}"');
    });
  });
});

describe('detectBvhUnits', () => {
  const skeleton = (scale: number) =>
    text([
      'HIERARCHY', 'ROOT Hips', '{', '  OFFSET 0 0 0', '  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation',
      '  JOINT Head', '  {', `    OFFSET 0 ${0.7 * scale} 0`, '    CHANNELS 3 Zrotation Xrotation Yrotation', '    End Site', '    {', `      OFFSET 0 ${0.2 * scale} 0`, '    }', '  }',
      '  JOINT Leg', '  {', `    OFFSET 0 ${-0.9 * scale} 0`, '    CHANNELS 3 Zrotation Xrotation Yrotation', '  }',
      '}', 'MOTION', 'Frames: 1', 'Frame Time: 0.01', '0 0 0 0 0 0 0 0 0 0 0 0',
    ]);
  it('tells metres, centimetres and millimetres apart by the skeleton height', () => {
    expect(detectBvhUnits(parseBvh(skeleton(1))).units).toBe('m');
    expect(detectBvhUnits(parseBvh(skeleton(100))).units).toBe('cm');
    expect(detectBvhUnits(parseBvh(skeleton(1000))).units).toBe('mm');
    expect(detectBvhUnits(parseBvh(skeleton(100))).height).toBeCloseTo(180, 6);
  });
});
