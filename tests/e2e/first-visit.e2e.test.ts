/**
 * What a first-time visitor meets (issue 14): a loading screen styled from the first paint whose
 * steps finish in order before the fight; playback in real time at 1x (slow motion only when
 * asked) with a readout of the time and the render rate; a camera that frames both characters
 * over the whole response from three-quarters, never along the line between them.
 */
import { afterAll, beforeAll, expect, inject, test } from 'vitest';
import { openBrowser, type BrowserSession } from './browser.ts';
import { hookState, waitForResult, waitReady, HARD_HIT_QUERY } from './page-helpers.ts';

let session: BrowserSession;

beforeAll(async () => {
  session = await openBrowser();
});

afterAll(async () => {
  await session?.close();
});


test('the first paint is the dark loading screen, whose four steps finish in order before the fight shows', async () => {
  const { page, errors } = session;
  // record every class the steps take, from the first paint on
  await page.addInitScript(() => {
    const w = window as unknown as { __steps: string[] };
    w.__steps = [];
    new MutationObserver((list) => {
      for (const m of list) {
        const li = m.target as HTMLElement;
        if (li.dataset?.step) w.__steps.push(`${li.dataset.step}:${li.className}`);
      }
    }).observe(document, { subtree: true, attributes: true, attributeFilter: ['class'] });
  });
  // hold the page's scripts back: what shows then is what index.html paints by itself
  let release!: () => void;
  const held = new Promise<void>((resolve) => (release = resolve));
  await page.route('**/*.js', async (route) => {
    await held;
    await route.continue().catch(() => undefined);
  });
  let first;
  try {
    // module scripts hold DOMContentLoaded back: wait for the painted loading screen instead
    await page.goto(`${inject('burstUrl')}?row=0`, { waitUntil: 'commit' });
    await page.waitForSelector('#loading li[data-step="response"]');
    await page.waitForTimeout(300);
    first = await page.evaluate(() => {
    const l = document.getElementById('loading')!;
    const r = l.getBoundingClientRect();
    return {
      body: getComputedStyle(document.body).backgroundColor,
      covers: r.width >= innerWidth && r.height >= innerHeight && getComputedStyle(l).display !== 'none',
      steps: [...l.querySelectorAll('li')].map((li) => (li as HTMLElement).dataset.step),
      active: [...l.querySelectorAll('li.active')].length,
      scripts: typeof window.__burst,
    };
    });
  } finally {
    release();
  }
  expect(first.scripts).toBe('undefined');
  expect(first.body).toBe('rgb(27, 29, 34)');
  expect(first.covers).toBe(true);
  expect(first.steps).toEqual(['module', 'library', 'database', 'response']);
  expect(first.active).toBe(1);
  await page.unrouteAll({ behavior: 'wait' });

  const s = await waitReady(page, { responder: true });
  expect(s.loading.finished).toEqual(['module', 'library', 'database', 'response']);
  expect(Object.values(s.loading.steps)).toEqual(['done', 'done', 'done', 'done']);
  const seen = await page.evaluate(() => (window as unknown as { __steps: string[] }).__steps);
  expect(seen.filter((x) => x.endsWith(':done'))).toEqual(['module:done', 'library:done', 'database:done', 'response:done']);
  // the screen goes once the first response is in, uncovering the fight
  await page.waitForFunction(() => !document.getElementById('loading'), null, { timeout: 10_000 });
  expect(errors).toEqual([]);
});

/** Scene seconds played per wall second over `ms`, read from the page's clock. */
async function playRate(ms: number): Promise<number> {
  return session.page.evaluate(async (wait) => {
    const h = window.__burst!;
    const p0 = h.playback.played, t0 = performance.now();
    await new Promise((r) => setTimeout(r, wait));
    return (h.playback.played - p0) / ((performance.now() - t0) / 1000);
  }, ms);
}

test('playback runs in real time at 1x whatever the render rate, between result frames, and slow motion only when asked', async () => {
  const { page, errors } = session;
  await page.goto(`${inject('burstUrl')}?row=0&loop=1`, { waitUntil: 'load' });
  const s = await waitReady(page, { responder: true });
  expect(s.controls.speed).toBe(1);
  expect(await page.locator('[data-control="speed-select"]').inputValue()).toBe('1');
  await page.evaluate(() => window.__burst!.play());
  // the drawn moments, while it plays
  const drawn = page.evaluate(async () => {
    const out: number[] = [];
    const t0 = performance.now();
    while (performance.now() - t0 < 3000) {
      out.push(window.__burst!.playback.drawnTime);
      await new Promise((r) => setTimeout(r, 50));
    }
    return out;
  });
  const rate = await playRate(4000);
  expect(rate).toBeGreaterThan(0.75);
  expect(rate).toBeLessThan(1.25);
  // frames are interpolated: drawn moments fall between the result's frames, not on them
  const fps = s.lastResult!.fps;
  const off = (await drawn).filter((t) => t > 0 && Math.abs(t * fps - Math.round(t * fps)) > 0.05);
  expect(off.length).toBeGreaterThan(0);
  // the readout: playback time over the length, seconds, and the render rate
  expect(await page.locator('#timeline .readout').innerText()).toMatch(/^\d+\.\d\d \/ \d+\.\d\d s$/);
  expect(await page.locator('#timeline .fps').innerText()).toMatch(/^\d+ fps$/);

  await page.selectOption('[data-control="speed-select"]', '0.25');
  await page.waitForFunction(() => window.__burst!.playback.speed === 0.25);
  expect((await hookState(page)).controls.speed).toBe(0.25);
  expect(new URL(page.url()).searchParams.get('speed')).toBe('0.25');
  // the panel's speed is a labelled choice too, and shows the same
  expect(await page.locator('[data-control="speed"] select').inputValue()).toMatch(/^0\.25x/);
  const slow = await playRate(4000);
  expect(slow).toBeGreaterThan(0.25 * 0.7);
  expect(slow).toBeLessThan(0.25 * 1.3);
  expect(errors).toEqual([]);
});

/** Waits for the camera to finish its glide, then reads where the fight sits in the picture. */
async function settledView() {
  const { page } = session;
  await page.waitForFunction(() => window.__burst!.camera.settling === false, null, { timeout: 20_000 });
  return page.evaluate(() => window.__burst!.viewCheck()!);
}

test('the camera frames both characters over the whole response from three-quarters, a knockdown too', async () => {
  const { page, errors } = session;
  await page.goto(`${inject('burstUrl')}?row=0&facing=0`, { waitUntil: 'load' });
  const s = await waitReady(page, { responder: true });
  let v = await settledView();
  // every body origin of both characters in every frame inside the picture
  expect(v.behind).toBe(0);
  expect(v.maxX).toBeLessThan(1);
  expect(v.maxY).toBeLessThan(1);
  // and not looking along the line from the attacker to the recipient (facing 0: the line-up)
  expect(v.lineAngleDeg).toBeGreaterThan(35);
  expect(v.lineAngleDeg).toBeLessThan(145);

  // a knockdown travels: the camera follows it to a new framing, and still holds everything
  await page.goto(`${inject('burstUrl')}?${HARD_HIT_QUERY}`, { waitUntil: 'load' });
  await waitReady(page, { responder: true });
  v = await settledView();
  expect(v.behind).toBe(0);
  expect(v.maxX).toBeLessThan(1);
  expect(v.maxY).toBeLessThan(1);
  expect(v.lineAngleDeg).toBeGreaterThan(35);
  expect(v.lineAngleDeg).toBeLessThan(145);

  // a new result glides the camera to its framing
  const n = (await hookState(page)).recomputeCount;
  await page.evaluate(() => window.__burst!.setControl('facingDeg', -90));
  await waitForResult(page, n);
  v = await settledView();
  expect(v.maxX).toBeLessThan(1);
  expect(v.maxY).toBeLessThan(1);
  expect(s.errors).toEqual([]);
  expect(errors).toEqual([]);
});
