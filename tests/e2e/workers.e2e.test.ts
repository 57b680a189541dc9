/**
 * Worker failures: when the render worker or the responder's worker dies, the page says so, starts
 * a new one, and carries on (the picture comes back; the next response is computed).
 */
import { afterAll, beforeAll, expect, inject, test } from 'vitest';
import { canvasStats, openBrowser, type BrowserSession } from './browser.ts';
import { hookState, typeControl, waitForResult, waitReady } from './page-helpers.ts';

let session: BrowserSession;

beforeAll(async () => {
  session = await openBrowser();
});

afterAll(async () => {
  await session?.close();
});

test('a render worker that dies is reported and replaced, and the picture comes back', async () => {
  const { page } = session;
  await page.goto(`${inject('burstUrl')}?row=0`, { waitUntil: 'load' });
  await waitReady(page, { responder: true });
  expect(await page.evaluate(() => window.__burst!.crashWorker('render'))).toBe(true);
  await page.waitForFunction(() => window.__burst!.workerEvents.some((e) => e.includes('render worker stopped')), null, { timeout: 30_000 });
  expect(await page.locator('#banner').innerText()).toContain('render worker stopped');
  // a new canvas joins the view with its first picture, and the clock runs again
  await page.waitForFunction(() => document.querySelectorAll('#viewport canvas').length === 1, null, { timeout: 30_000 });
  await page.waitForTimeout(800);
  const stats = await canvasStats(page);
  expect(stats.colours).toBeGreaterThan(5);
  const t0 = (await hookState(page)).playback.time;
  await page.waitForTimeout(500);
  expect((await hookState(page)).playback.time).not.toBe(t0);
});

for (const worker of ['physics', 'search', 'responder']) {
  test(`a ${worker} worker that dies is reported and replaced, and the next response is computed`, async () => {
    const { page } = session;
    await page.goto(`${inject('burstUrl')}?row=0&facing=0`, { waitUntil: 'load' });
    const s0 = await waitReady(page, { responder: true });
    expect(await page.evaluate((w) => window.__burst!.crashWorker(w), worker)).toBe(true);
    // the next response needs the worker: the page reports the death and the response is computed
    // by its replacement (a physics or host death is reported at once, a search death when next used)
    await typeControl(page, 'facingDeg', 70);
    const r = await waitForResult(page, s0.recomputeCount);
    expect(JSON.parse(r.key)[0]).toBe(70);
    expect(r.frameCount).toBeGreaterThan(10);
    const s = await hookState(page);
    expect(s.workerEvents.join(' ')).toMatch(new RegExp(`the ${worker} worker stopped .*a new one was started`));
    expect(s.counts.workerDeaths).toBe(1);
    expect(await page.locator('#banner').innerText()).toContain(`${worker} worker stopped`);
  });
}
