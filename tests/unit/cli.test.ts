import { spawnSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, test } from 'vitest';

const root = fileURLToPath(new URL('../..', import.meta.url));
const burst = (...args: string[]) =>
  spawnSync(process.execPath, ['bin/burst.js', ...args], { cwd: root, encoding: 'utf8', timeout: 60_000 });

describe('burst CLI', () => {
  test('--help lists every command', () => {
    const r = burst('--help');
    expect(r.status).toBe(0);
    for (const name of ['import', 'library', 'search', 'respond', 'bench']) expect(r.stdout).toMatch(new RegExp(`^  ${name} `, 'm'));
  });

  test('--version prints the package version', () => {
    const r = burst('--version');
    const pkg = JSON.parse(readFileSync(`${root}/package.json`, 'utf8')) as { version: string };
    expect(r.status).toBe(0);
    expect(r.stdout.trim()).toBe(pkg.version);
  });

  test('an unknown flag exits non-zero and names the flag', () => {
    const r = burst('--frobnicate');
    expect(r.status).not.toBe(0);
    expect(r.stderr).toContain('--frobnicate');
  });

  test('an unknown command exits non-zero and names the command', () => {
    const r = burst('frobnicate');
    expect(r.status).not.toBe(0);
    expect(r.stderr).toContain('"frobnicate"');
  });
});
