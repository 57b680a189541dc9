/**
 * Issue 13, item 1 in the page: a dropped file that fails does not make later drops fail. A BVH
 * whose MOTION holds a value beyond float32 (it used to be written as NaN poses that poisoned the
 * page library until reload) is refused and named; a good file dropped after it, and one dropped
 * with it, still join the library.
 */
import { readFileSync } from 'node:fs';
import { afterAll, beforeAll, expect, inject, test } from 'vitest';
import { openBrowser, type BrowserSession } from './browser.ts';
import { dropFiles, hookState, waitReady } from './page-helpers.ts';

let session: BrowserSession;

beforeAll(async () => {
  session = await openBrowser();
});

afterAll(async () => {
  await session?.close();
});

const GOOD = readFileSync(new URL('../fixtures/bvh/cmu-tpose.bvh', import.meta.url), 'utf8');

/** GOOD with its first MOTION row's first value replaced by `value`. */
function withFirstValue(value: string): string {
  const lines = GOOD.split('\n');
  const row = lines.findIndex((l) => l.trim().startsWith('Frame Time')) + 1;
  const vals = lines[row]!.trim().split(/\s+/);
  vals[0] = value;
  lines[row] = vals.join(' ');
  return lines.join('\n');
}

test('a dropped BVH with a value beyond float32 is refused and named; good files dropped after it and with it join the library', async () => {
  const { page, errors } = session;
  await page.goto(`${inject('burstUrl')}?row=0`, { waitUntil: 'load' });
  const s0 = await waitReady(page);
  const shipped = s0.library.length;

  await dropFiles(page, [{ name: 'overflow_first.bvh', text: withFirstValue('1e39') }]);
  await page.waitForFunction(() => (window.__burst?.errors.length ?? 0) > 0, null, { timeout: 30_000 });
  const s1 = await hookState(page);
  expect(s1.errors.join('\n')).toContain('overflow_first.bvh');
  expect(s1.library).not.toContain('overflow_first');
  expect(s1.library.length).toBe(shipped);

  // The next drop is not poisoned by the first: the good file joins.
  await dropFiles(page, [{ name: 'good_after.bvh', text: GOOD }]);
  await page.waitForFunction(() => window.__burst?.library.includes('good_after'), null, { timeout: 30_000 });
  // ... and a drop of a bad and a good file together keeps the good one.
  await dropFiles(page, [
    { name: 'overflow_again.bvh', text: withFirstValue('3.5e38') },
    { name: 'good_with.bvh', text: GOOD },
  ]);
  await page.waitForFunction(() => window.__burst?.library.includes('good_with'), null, { timeout: 30_000 });
  const s2 = await hookState(page);
  expect(s2.library).not.toContain('overflow_again');
  expect(s2.library.filter((n) => n.startsWith('good_'))).toEqual(['good_after', 'good_with']);
  expect(await page.locator('#library-list li[data-clip="good_after"]').count()).toBe(1);
  expect(await page.locator('#library-list li[data-clip="good_with"]').count()).toBe(1);
  await expect.poll(async () => (await hookState(page)).errors.join('\n')).toContain('overflow_again.bvh');
  expect(errors).toEqual([]);
});
