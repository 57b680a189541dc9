/**
 * The first-visit help panel (issue 14, item 7): it opens by itself on a first visit, says what
 * the demo shows, what each control does and what the colours mean, stays out of the part of the
 * view where the camera frames the fight (at 800x600 too), closes, opens again with "?", and a
 * second visit starts without it.
 */
import { afterAll, beforeAll, expect, inject, test } from 'vitest';
import { openBrowser, type BrowserSession } from './browser.ts';
import { waitReady } from './page-helpers.ts';

let session: BrowserSession;

beforeAll(async () => {
  session = await openBrowser();
});

afterAll(async () => {
  await session?.close();
});

type Box = { x: number; y: number; w: number; h: number };
const overlap = (a: Box, b: Box): boolean => a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;

test('the help opens on the first visit, out of the fight\'s part of the view; closes, reopens with "?", and not on the second visit', async () => {
  const { page, errors } = session;
  await page.setViewportSize({ width: 800, height: 600 });
  await page.goto(`${inject('burstUrl')}?row=0`, { waitUntil: 'load' });
  const s = await waitReady(page, { responder: true });
  const help = page.locator('#help');
  expect(await help.isVisible()).toBe(true);
  const text = await help.innerText();
  for (const words of ['facing', 'reaction delay', 'friction', 'strike strength', 'scales the momentum of the strike', 'click hit',
    'before the impact', 'transition', 'found clip', 'attacker', 'simulation 1', 'simulation 2', 'final blend']) {
    expect(text).toContain(words);
  }
  // the camera frames the fight in the part of the view the help leaves clear
  const boxes = await page.evaluate(() => {
    const b = (el: Element) => { const r = el.getBoundingClientRect(); return { x: r.x, y: r.y, w: r.width, h: r.height }; };
    return { help: b(document.getElementById('help')!), view: b(document.getElementById('viewport')!), gui: b(document.getElementById('gui')!) };
  });
  const clear = s.clear!;
  const c = { x: boxes.view.x + clear.left, y: boxes.view.y + clear.top, w: clear.right - clear.left, h: clear.bottom - clear.top };
  expect(overlap(c, boxes.help)).toBe(false);
  expect(overlap(boxes.gui, boxes.help)).toBe(false);
  const v = await page.evaluate(() => window.__burst!.viewCheck()!);
  expect(v.clear.minU).toBeGreaterThanOrEqual(0);
  expect(v.clear.maxU).toBeLessThanOrEqual(1);

  // closed by its button, opened and closed again by "?"
  await page.locator('#help .help-close').click();
  expect(await help.isVisible()).toBe(false);
  await page.locator('#help-button').click();
  expect(await help.isVisible()).toBe(true);
  await page.locator('#help-button').click();
  expect(await help.isVisible()).toBe(false);

  // the second visit starts without it, and "?" still opens it
  await page.reload({ waitUntil: 'load' });
  await waitReady(page);
  expect(await help.isVisible()).toBe(false);
  await page.locator('#help-button').click();
  expect(await help.isVisible()).toBe(true);
  expect(errors).toEqual([]);
});
