/**
 * The layout from 800x600 to 4K (issue 14, item 10): the 3D view keeps most of the window and a clear
 * part that no panel covers, where the camera frames the whole fight; the status line overlaps no
 * control; the plot's title, legend and tick labels never overprint, and the plot and the timeline
 * label time with its unit; the ground grid shows. Screenshots of a knockdown at both sizes go to
 * docs/ (demo-1600x1000.png, demo-800x600.png).
 */
import { mkdirSync, readFileSync, statSync } from 'node:fs';
import { afterAll, beforeAll, expect, inject, test } from 'vitest';
import { openBrowser, type BrowserSession } from './browser.ts';
import { holdAt, viewPixels, waitReady, KNOCKDOWN_QUERY } from './page-helpers.ts';

let session: BrowserSession;

beforeAll(async () => {
  session = await openBrowser();
});

afterAll(async () => {
  await session?.close();
});


type Box = { x: number; y: number; w: number; h: number };
const overlap = (a: Box, b: Box): boolean => a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;

for (const [width, height] of [[1600, 1000], [800, 600], [3840, 2160]] as const) {
  test(`at ${width}x${height}: a view that is not squeezed, nothing overprinted, time in seconds, the fight in the clear`, async () => {
    const { page, errors } = session;
    await page.setViewportSize({ width, height });
    await page.goto(`${inject('burstUrl')}?${KNOCKDOWN_QUERY}`, { waitUntil: 'load' });
    const s = await waitReady(page, { responder: true });
    const r = s.lastResult!;
    expect(r.contact).toBe(true);

    const rects = await page.evaluate(() => {
      const box = (el: Element | null) => {
        if (!el) return null;
        const b = el.getBoundingClientRect();
        return { x: b.x, y: b.y, w: b.width, h: b.height };
      };
      return {
        view: box(document.getElementById('viewport')),
        status: box(document.getElementById('status')),
        gui: box(document.getElementById('gui')),
        side: box(document.getElementById('side')),
        dock: box(document.getElementById('dock')),
        clipCell: box(document.querySelector('#candidates tr[data-index="0"] td:nth-child(2)')),
      };
    });
    // the 3D view keeps most of the window's height
    expect(rects.view!.h).toBeGreaterThanOrEqual(0.6 * height);
    // the status line covers no control
    for (const other of [rects.gui!, rects.side!, rects.dock!]) expect(overlap(rects.status!, other)).toBe(false);
    expect(rects.status!.y + rects.status!.h).toBeLessThanOrEqual(rects.view!.y + rects.view!.h);
    // candidate names have room (not cut to a letter)
    expect(rects.clipCell!.w).toBeGreaterThan(90);
    // a clear part of the view no panel covers, and the camera frames the whole response in it
    const clear = s.clear!;
    expect(clear.right - clear.left).toBeGreaterThan(0.35 * rects.view!.w);
    expect(clear.bottom - clear.top).toBeGreaterThan(0.45 * rects.view!.h);
    for (const other of [rects.gui!, rects.side!, rects.status!]) {
      const c = { x: rects.view!.x + clear.left, y: rects.view!.y + clear.top, w: clear.right - clear.left, h: clear.bottom - clear.top };
      expect(overlap(c, other)).toBe(false);
    }
    const v = await page.evaluate(() => window.__burst!.viewCheck()!);
    expect(v.clear.minU).toBeGreaterThanOrEqual(0);
    expect(v.clear.maxU).toBeLessThanOrEqual(1);
    expect(v.clear.minV).toBeGreaterThanOrEqual(0);
    expect(v.clear.maxV).toBeLessThanOrEqual(1);

    // the plot's text: no two pieces overprint, all inside the plot; time ticks carry their unit
    // (the labels of the result's plot, not of the preview drawn before it)
    await page.waitForFunction(() => window.__burst!.labels?.plot.some((l) => l.text === 'final blend') ?? false, null, { timeout: 20_000 });
    const labels = (await page.evaluate(() => window.__burst!.labels))!;
    const plot = labels.plot;
    for (let i = 0; i < plot.length; i++) {
      const a = plot[i]!;
      expect(a.x).toBeGreaterThanOrEqual(0);
      expect(a.x + a.w).toBeLessThanOrEqual(labels.plotSize[0] + 0.5);
      for (let j = i + 1; j < plot.length; j++) expect(overlap(a, plot[j]!), `"${a.text}" and "${plot[j]!.text}"`).toBe(false);
    }
    for (const text of ['waist height (m) over time (s)', 'before', 'transition', 'after', 'simulation 1', 'simulation 2', 'final blend']) {
      expect(plot.map((l) => l.text)).toContain(text);
    }
    const seconds = (list: { text: string }[]) => list.filter((l) => /^\d+(\.\d+)? s$/.test(l.text)).length;
    expect(seconds(plot)).toBeGreaterThanOrEqual(3);
    expect(seconds(labels.timeline)).toBeGreaterThanOrEqual(2);
    for (let i = 1; i < labels.timeline.length; i++) expect(overlap(labels.timeline[i - 1]!, labels.timeline[i]!)).toBe(false);

    // hold in the knockdown, the body on the floor at the end of the transition, for the picture
    // (docs/ keeps the two sizes the README and docs/demo.md show; 4K is checked, not kept)
    await holdAt(page, r.transition ? r.transition.end : 1);
    if (width > 2000) {
      expect(errors).toEqual([]);
      return;
    }
    mkdirSync('docs', { recursive: true });
    const path = `docs/demo-${width}x${height}.png`;
    await page.screenshot({ path });
    expect(readFileSync(path).subarray(1, 4).toString('latin1')).toBe('PNG');
    expect(statSync(path).size).toBeGreaterThan(30_000);
    expect(errors).toEqual([]);
  });
}

test('the ground grid shows around the fight: light lines on the darker ground, near the camera too', async () => {
  const { page } = session;
  await page.setViewportSize({ width: 1280, height: 800 });
  await page.goto(`${inject('burstUrl')}?row=0&hold=1`, { waitUntil: 'load' });
  await waitReady(page, { responder: true });
  await holdAt(page, 0);
  const px = await viewPixels(page);
  const w = 160, h = px.length / 3 / w;
  // the bottom fifth of the picture is ground near the camera, below the characters' feet
  let lines = 0, ground = 0;
  for (let y = Math.floor(0.8 * h); y < h; y++) {
    for (let x = 0; x < w; x++) {
      const i = 3 * (y * w + x);
      const sum = px[i]! + px[i + 1]! + px[i + 2]!;
      if (sum > 240) lines++;
      else if (sum < 200) ground++;
    }
  }
  const total = (h - Math.floor(0.8 * h)) * w;
  expect(ground / total).toBeGreaterThan(0.5);
  expect(lines / total).toBeGreaterThan(0.01);
});

test('the head has a face: its dark eyes show from the front and not from behind', async () => {
  const { page } = session;
  await page.setViewportSize({ width: 1280, height: 800 });
  // a recipient standing still, the attacker far off (the strike misses)
  await page.goto(`${inject('burstUrl')}?row=0&hold=1&distance=3`, { waitUntil: 'load' });
  await waitReady(page, { responder: true });
  const HEAD = 3;
  const dark = async (side: 1 | -1): Promise<number> => {
    await page.evaluate(({ side, head }) => {
      const h = window.__burst!;
      const p = h.bodyPose('recipient', head, 0)!;
      const [x, y, z] = p.position as [number, number, number];
      const f = p.forward as [number, number, number];
      const n = Math.hypot(f[0], f[2]);
      // 0.16 m above the head joint is the middle of the head (humanoid.ts)
      const c: [number, number, number] = [x, y + 0.17, z];
      h.lookAt([c[0] + (side * 0.8 * f[0]) / n, c[1] + 0.05, c[2] + (side * 0.8 * f[2]) / n], c);
    }, { side, head: HEAD });
    // Twice: the first may draw before the worker has begun any glide the new view starts; the
    // second waits for that glide to end and draws a fresh frame.
    await holdAt(page, 0);
    await holdAt(page, 0);
    const px = await viewPixels(page);
    const w = 160, hgt = px.length / 3 / w;
    let count = 0;
    for (let y = Math.floor(0.25 * hgt); y < 0.75 * hgt; y++) {
      for (let x = Math.floor(0.3 * w); x < 0.7 * w; x++) {
        const i = 3 * (y * w + x);
        if (px[i]! + px[i + 1]! + px[i + 2]! < 50) count++;
      }
    }
    return count;
  };
  const front = await dark(1);
  const back = await dark(-1);
  expect(front).toBeGreaterThan(8);
  expect(back).toBeLessThan(front / 4);
});
