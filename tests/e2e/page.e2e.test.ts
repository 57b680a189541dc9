import { afterAll, beforeAll, expect, inject, test } from 'vitest';
import { canvasStats, openBrowser, type BrowserSession } from './browser.ts';

let session: BrowserSession;

beforeAll(async () => {
  session = await openBrowser();
});

afterAll(async () => {
  await session?.close();
});

test('the page loads and draws a canvas that is not blank, with no console errors', async () => {
  const { page, errors } = session;
  await page.goto(inject('burstUrl'), { waitUntil: 'load' });
  await page.waitForSelector('#viewport canvas');
  await page.waitForTimeout(500);
  const stats = await canvasStats(page);
  expect(stats.width).toBeGreaterThan(100);
  // A blank canvas has a single colour; the ground, the grid and the shading give several.
  expect(stats.colours).toBeGreaterThan(5);
  expect(stats.nonBackground).toBeGreaterThan(0.05);
  expect(errors).toEqual([]);
});
