import { describe, expect, test } from 'vitest';
import { CliError, numberFlag, parseArgs } from '../../src/cli/command.ts';

describe('parseArgs', () => {
  const spec = { facing: 'string', json: 'boolean' } as const;

  test('reads --flag value, --flag=value, switches and positionals', () => {
    const r = parseArgs(['a.bvh', '--facing', '90', '--json', 'b.bvh'], spec);
    expect(r.flags).toEqual({ facing: '90', json: true });
    expect(r.positional).toEqual(['a.bvh', 'b.bvh']);
    expect(parseArgs(['--facing=-45'], spec).flags.facing).toBe('-45');
  });

  test('refuses an unknown flag by name, and a missing value', () => {
    expect(() => parseArgs(['--facnig', '3'], spec)).toThrow(/unknown flag --facnig/);
    expect(() => parseArgs(['--facing'], spec)).toThrow(/--facing needs a value/);
    expect(() => parseArgs(['--json=1'], spec)).toThrow(CliError);
  });

  test('numberFlag names the flag and the bad value', () => {
    expect(numberFlag({ delay: '0.2' }, 'delay', 0.15)).toBe(0.2);
    expect(numberFlag({}, 'delay', 0.15)).toBe(0.15);
    expect(() => numberFlag({ delay: 'soon' }, 'delay', 0)).toThrow('--delay: expected a number, got "soon"');
  });
});
