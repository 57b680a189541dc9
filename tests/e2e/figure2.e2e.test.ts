/**
 * Figure 2 as the paper's (issue 14, item 4): a strip of eight small views of the same strike at
 * the eight facings, out of the main scene (the fight's picture does not change as it fills),
 * every cell drawn and labelled, and a click on one takes its facing, which computes exactly the
 * response that cell showed.
 */
import { afterAll, beforeAll, expect, inject, test } from 'vitest';
import { openBrowser, type BrowserSession } from './browser.ts';
import { holdAt, hookState, pixelChange, viewPixels, waitForResult, waitReady } from './page-helpers.ts';

let session: BrowserSession;

beforeAll(async () => {
  session = await openBrowser();
});

afterAll(async () => {
  await session?.close();
});

/** Distinct colours in each eighth of the strip's canvas. */
async function cellColours(): Promise<number[]> {
  return session.page.evaluate(() => {
    const src = document.getElementById('figure2') as HTMLCanvasElement;
    const w = 320, h = Math.max(8, Math.round((src.clientHeight / Math.max(1, src.clientWidth)) * w));
    const c = document.createElement('canvas');
    c.width = w; c.height = h;
    const ctx = c.getContext('2d')!;
    ctx.drawImage(src, 0, 0, w, h);
    const d = ctx.getImageData(0, 0, w, h).data;
    const out: number[] = [];
    for (let k = 0; k < 8; k++) {
      const seen = new Set<number>();
      for (let y = 0; y < h; y++) for (let x = Math.ceil((k * w) / 8) + 2; x < ((k + 1) * w) / 8 - 2; x++) {
        const i = 4 * (y * w + x);
        seen.add((d[i]! << 16) | (d[i + 1]! << 8) | d[i + 2]!);
      }
      out.push(seen.size);
    }
    return out;
  });
}

test('the strip shows all eight facings out of the main scene, and a click takes a cell\'s facing', async () => {
  const { page, errors } = session;
  await page.setViewportSize({ width: 1280, height: 800 });
  await page.goto(`${inject('burstUrl')}?row=1&facing=0`, { waitUntil: 'load' });
  const s = await waitReady(page, { responder: true });
  const t = s.lastResult!.transition ? s.lastResult!.transition.end : 1;
  await holdAt(page, t);
  const before = await viewPixels(page);
  // right after the main result, before the background fills the strip: its cells are empty
  const empty = await cellColours();
  const filledThen = (await hookState(page)).facingRow.filled;
  await page.waitForFunction(() => window.__burst!.facingRow.filled === 8, null, { timeout: 150_000 });
  await holdAt(page, t);
  // the fight's picture is the same with the strip full: the strip is not in its scene
  expect(pixelChange(before, await viewPixels(page))).toBeLessThan(0.002);
  // every cell drawn (a figure has many colours, an empty cell few), each labelled with its facing
  const full = await cellColours();
  for (let k = 0; k < 8; k++) {
    expect(full[k]!, `cell ${k}`).toBeGreaterThan(40);
  }
  if (filledThen === 0) expect(Math.max(...empty)).toBeLessThan(40);
  const labels = await page.locator('#strip .cells button').allTextContents();
  expect(labels).toEqual(['0°', '45°', '90°', '135°', '180°', '-135°', '-90°', '-45°']);
  for (const b of await page.locator('#strip .cells button').all()) expect(await b.isVisible()).toBe(true);
  expect(await page.locator('#strip .cells button.current').getAttribute('data-facing')).toBe('0');

  // a click on the 90 degree cell takes its facing: the response is the one the cell showed
  const row = (await hookState(page)).facingRow;
  const n = (await hookState(page)).recomputeCount;
  await page.locator('#strip .cells button[data-facing="90"]').click();
  const r = await waitForResult(page, n);
  expect(JSON.parse(r.key)[0]).toBe(90);
  expect(r.recipientHash).toBe(row.hashes['90']);
  expect(Number(await page.inputValue('[data-control="facingDeg"] input'))).toBe(90);
  expect(await page.locator('#strip .cells button.current').getAttribute('data-facing')).toBe('90');
  expect(errors).toEqual([]);
});

test('the strip is drawn again when its results or the view direction change, never just because the fight plays', async () => {
  const { page, errors } = session;
  await page.setViewportSize({ width: 1280, height: 800 });
  await page.goto(`${inject('burstUrl')}?row=1&facing=0`, { waitUntil: 'load' });
  await waitReady(page, { responder: true });
  await page.waitForFunction(() => window.__burst!.facingRow.filled === 8, null, { timeout: 150_000 });
  // the last result's still drawn (within the strip's 150 ms limit, reported by the clock within
  // 100 ms) and the camera settled: the count stays the same for a second and a half
  const renders = async () => (await hookState(page)).facingRow.renders;
  let filled = await renders();
  for (let quiet = 0; quiet < 1500; ) {
    await page.waitForTimeout(300);
    const now = await renders();
    quiet = now === filled ? quiet + 300 : 0;
    filled = now;
  }
  expect(filled).toBeGreaterThan(0);
  // two seconds of playback with the camera still: the fight moves, the strip is not drawn
  const played = (await hookState(page)).playback.played;
  await page.evaluate(() => window.__burst!.play());
  await page.waitForTimeout(2500);
  const h = await hookState(page);
  expect(h.playback.played - played).toBeGreaterThan(0.5);
  expect(h.render!.frames).toBeGreaterThan(0);
  expect(h.facingRow.renders).toBe(filled);
  // the view turns: the cells follow its direction
  await page.evaluate(() => {
    const p = window.__burst!.bodyPose('recipient', 0, 0)!.position as [number, number, number];
    window.__burst!.lookAt([p[0] - 4, 1.6, p[2] + 1], [p[0], 0.9, p[2]]);
  });
  await page.waitForFunction((n) => window.__burst!.facingRow.renders > n, filled, { timeout: 10_000 });
  expect(errors).toEqual([]);
});
