/**
 * The demo page with its responder: moving the facing slider recomputes (the result and the
 * picture change), the main thread stays free during three recomputes, and a screenshot of
 * the page goes to docs/screenshot.png for the README. These need the responder: they fail, not
 * skip, when the page has none.
 */
import { mkdirSync, readFileSync, statSync } from 'node:fs';
import { afterAll, beforeAll, expect, inject, test } from 'vitest';
import { canvasStats, openBrowser, type BrowserSession } from './browser.ts';
import { dragSlider, holdAt, hookState, pixelChange, typeControl, viewPixels, waitForResult, waitReady } from './page-helpers.ts';

let session: BrowserSession;

beforeAll(async () => {
  session = await openBrowser();
});

afterAll(async () => {
  await session?.close();
});

test('moving the facing slider recomputes in the workers: the match or motion changes, and so does the picture', async () => {
  const { page, errors } = session;
  // the Figure 2 row off, so the picture changes only through the main result
  await page.goto(`${inject('burstUrl')}?facing=0&row=0`, { waitUntil: 'load' });
  const s0 = await waitReady(page, { responder: true });
  const r0 = s0.lastResult!;
  expect(r0.frameCount).toBeGreaterThan(10);
  // a moment after the impact, where the facing shows
  const t = r0.transition ? r0.transition.end : r0.frameCount / r0.fps / 2;
  await holdAt(page, t);
  const before = await viewPixels(page);

  // drag the slider from 0 degrees (its middle) most of the way to +180
  await dragSlider(page, 'facingDeg', 0.85);
  await waitForResult(page, s0.recomputeCount);
  const facing = Number(new URL(page.url()).searchParams.get('facing'));
  expect(facing).toBeGreaterThan(90);
  expect(facing).toBeLessThanOrEqual(180);
  // The drag's last value: a result for a value on the way may be shown first, between the end of
  // its computation and the start of the one waiting its turn (a CI run showed 22 for 125; the
  // drag test asserts the coalescing itself).
  await page.waitForFunction((f) => {
    const h = window.__burst;
    return !!h && !h.busy && !!h.lastResult && JSON.parse(h.lastResult.key)[0] === f;
  }, facing, { timeout: 90_000 });
  const r1 = (await hookState(page)).lastResult!;
  expect(JSON.parse(r1.key)[0]).toBe(facing);
  expect(r1.key).not.toBe(r0.key);
  const matchChanged = JSON.stringify(r1.match) !== JSON.stringify(r0.match);
  expect(matchChanged || r1.recipientHash !== r0.recipientHash).toBe(true);
  expect(r1.recipientHash).not.toBe(r0.recipientHash);

  await holdAt(page, t);
  const after = await viewPixels(page);
  // the recipient turned by over 90 degrees: a visible share of the view changed
  expect(pixelChange(before, after)).toBeGreaterThan(0.003);
  expect(errors).toEqual([]);
});

test('the main thread stays free through each of three recomputes in a row: the response is computed in the workers', async () => {
  const { page, errors } = session;
  // The Figure 2 strip off, so that the main result's recomputes are the only work. How long the
  // main thread's tasks and scripts run during a recompute is a figure of bench/page.bench.ts
  // (a timed bound here failed on a loaded machine: one 89 ms frame in a CI run); this asserts the
  // property that would be false if the response ran on the main thread: its other tasks run meanwhile.
  await page.goto(`${inject('burstUrl')}?facing=0&row=0`, { waitUntil: 'load' });
  let count = (await waitReady(page, { responder: true })).recomputeCount;
  const drawnBefore = (await hookState(page)).render?.frames ?? 0;
  await page.evaluate(() => {
    // a task every 5 ms notes whether a computation is under way (started and not yet shown): the
    // ticks during each computation, and its length on the page's clock
    const w = window as unknown as { __computes: { ticks: number; ms: number }[] };
    const h = window.__burst!;
    w.__computes = [];
    let started = h.counts.started, shownCount = h.recomputeCount, since = -1, ticks = 0;
    const tick = (): void => {
      const now = performance.now();
      if (h.counts.started !== started) {
        started = h.counts.started;
        if (since < 0) [since, ticks] = [now, 0];
      } else if (since >= 0) ticks++;
      if (h.recomputeCount !== shownCount) {
        shownCount = h.recomputeCount;
        if (since >= 0) w.__computes.push({ ticks, ms: now - since });
        since = -1;
      }
      setTimeout(tick, 5);
    };
    setTimeout(tick, 5);
  });
  const keys = new Set<string>();
  for (const facing of [40, 95, -150]) {
    await typeControl(page, 'facingDeg', facing);
    const r = await waitForResult(page, count);
    count = (await hookState(page)).recomputeCount;
    keys.add(r.key);
  }
  expect(keys.size).toBe(3);
  const computes = await page.evaluate(() => (window as unknown as { __computes: { ticks: number; ms: number }[] }).__computes);
  // each recompute was seen start and end, and the main thread ran other tasks between (a response
  // computed on it would hold them all back: at most the one tick that ends it; 35-60 ran here)
  expect(computes.length, JSON.stringify(computes)).toBe(3);
  for (const c of computes) expect(c.ticks, JSON.stringify(computes)).toBeGreaterThanOrEqual(5);
  // and the renderer kept drawing
  expect((await hookState(page)).render?.frames ?? 0).toBeGreaterThan(drawnBefore);
  expect(errors).toEqual([]);
});

test('a change made while a response computes makes that response stale: it is dropped, and only the newest is shown', async () => {
  const { page } = session;
  await page.goto(`${inject('burstUrl')}?facing=0&row=0`, { waitUntil: 'load' });
  const s0 = await waitReady(page, { responder: true });
  // one change; as soon as its request is in the workers (before it can return), another
  await page.evaluate(async (started) => {
    const h = window.__burst!;
    h.setControl('facingDeg', 50);
    await new Promise<void>((resolve) => {
      const check = (): void => {
        if (h.counts.started > started) resolve();
        else setTimeout(check, 0);
      };
      check();
    });
    h.setControl('facingDeg', -70);
  }, s0.counts.started);
  const r = await waitForResult(page, s0.recomputeCount);
  const s1 = await hookState(page);
  expect(JSON.parse(r.key)[0]).toBe(-70);
  expect(s1.counts.stale).toBe(s0.counts.stale + 1);
  expect(s1.counts.shown).toBe(s0.counts.shown + 1);
  expect(s1.recomputeCount).toBe(s0.recomputeCount + 1);
});

test('a screenshot of the page lands in docs/screenshot.png', async () => {
  const { page, errors } = session;
  await page.goto(`${inject('burstUrl')}?facing=60`, { waitUntil: 'load' });
  const s = await waitReady(page, { responder: true });
  const r = s.lastResult!;
  // let the Figure 2 row fill in, then hold in the middle of the transition
  await page.waitForFunction(() => (window.__burst?.facingRow.filled ?? 0) >= 8, null, { timeout: 150_000 }).catch(() => undefined);
  await holdAt(page, r.transition ? (r.transition.start + r.transition.end) / 2 : 1);
  const stats = await canvasStats(page);
  expect(stats.colours).toBeGreaterThan(5);
  mkdirSync('docs', { recursive: true });
  await page.screenshot({ path: 'docs/screenshot.png' });
  const png = readFileSync('docs/screenshot.png');
  expect(png.subarray(1, 4).toString('latin1')).toBe('PNG');
  expect(statSync('docs/screenshot.png').size).toBeGreaterThan(30_000);
  expect(errors).toEqual([]);
});
