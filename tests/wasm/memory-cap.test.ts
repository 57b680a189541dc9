/**
 * Bounded memory (issue: hardening, item 2): the most a caller can ask of one response (every
 * option at the end of its documented range, validate-options.ts) computes under a 256 MB heap cap,
 * in a process of its own; and an option beyond its range is refused before anything is allocated.
 */
import { spawnSync } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { afterAll, expect, test } from 'vitest';

const root = fileURLToPath(new URL('../..', import.meta.url));
const dir = mkdtempSync(join(tmpdir(), 'burst-memcap-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

function runCapped(options: object, heapMb: number) {
  const script = join(dir, `respond-${Math.random().toString(36).slice(2)}.mts`);
  writeFileSync(
    script,
    `import { createResponder, loadShippedLibrary } from ${JSON.stringify(join(root, 'src/node.ts'))};
const responder = createResponder({ library: await loadShippedLibrary(), options: ${JSON.stringify(options)} });
try {
  const r = await responder.respond({ attackerClip: 'humanoid3d_spinkick', recipientClip: 'humanoid3d_walk', facingDeg: 90 });
  console.log(JSON.stringify({ frames: r.frameCount, heapMb: process.memoryUsage().heapUsed / 1048576 }));
} finally {
  responder.free();
}
`,
  );
  return spawnSync(process.execPath, [`--max-old-space-size=${heapMb}`, '--import', 'tsx', script], { cwd: root, encoding: 'utf8', timeout: 120_000 });
}

test('the largest response the options allow computes under a 256 MB heap', () => {
  const r = runCapped({ afterTime: 10, maxBursts: 8, search: { latest: 2, alternatives: 32, alternativeBand: 10 } }, 256);
  expect(r.status, r.stderr).toBe(0);
  const out = JSON.parse(r.stdout.trim().split('\n').pop()!);
  expect(out.frames).toBeGreaterThan(0);
  expect(out.heapMb).toBeLessThan(256);
}, 150_000);

test('an option beyond its range is refused by name before the response starts', () => {
  const r = runCapped({ search: { latest: 1000 } }, 256);
  expect(r.status).not.toBe(0);
  expect(r.stderr).toMatch(/Burst\.Respond.*search\.latest/);
}, 150_000);
