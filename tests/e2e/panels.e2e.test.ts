/**
 * The panels around the view: the Figure 2 row computed in the background (its 0 degree slot is
 * the main response at facing 0, exactly), a picked candidate's ghost in the picture, and the
 * export of the current result as JSON and BVH downloads.
 */
import { readFileSync } from 'node:fs';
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

test('the Figure 2 row fills in the background, one response per 45 degrees, its 0 degree slot equal to the main response', async () => {
  const { page, errors } = session;
  await page.goto(`${inject('burstUrl')}?facing=0&row=1`, { waitUntil: 'load' });
  const s = await waitReady(page, { responder: true });
  await page.waitForFunction(() => window.__burst!.facingRow.filled === window.__burst!.facingRow.size, null, { timeout: 150_000 });
  const row = (await hookState(page)).facingRow;
  expect(Object.keys(row.hashes).sort()).toEqual(['-135', '-45', '-90', '0', '135', '180', '45', '90']);
  expect(row.hashes['0']).toBe(s.lastResult!.recipientHash);
  // different facings, different motion
  expect(new Set(Object.values(row.hashes)).size).toBeGreaterThan(4);
  expect(errors).toEqual([]);
});

test("picking a search candidate shows its ghost in the picture", async () => {
  const { page } = session;
  await page.goto(`${inject('burstUrl')}?facing=0&row=0`, { waitUntil: 'load' });
  const s = await waitReady(page, { responder: true });
  const r = s.lastResult!;
  expect(r.alternatives).toBeGreaterThan(0);
  const t = r.transition ? r.transition.end + 0.2 : 1;
  await holdAt(page, t);
  const without = await viewPixels(page);
  await page.locator('#candidates tr[data-index="1"]').click();
  await holdAt(page, t);
  const withGhost = await viewPixels(page);
  expect(await page.locator('#candidates tr.picked').count()).toBe(1);
  expect(pixelChange(without, withGhost)).toBeGreaterThan(0.002);
  // picking it again clears it
  await page.locator('#candidates tr[data-index="1"]').click();
  await holdAt(page, t);
  expect(pixelChange(without, await viewPixels(page))).toBeLessThan(0.002);
});

test('the current result downloads as JSON and as BVH', async () => {
  const { page } = session;
  await page.goto(`${inject('burstUrl')}?facing=30&row=0`, { waitUntil: 'load' });
  const s = await waitReady(page, { responder: true });
  const r = s.lastResult!;
  await page.locator('.lil-gui .lil-title', { hasText: 'export current result' }).click();

  const [json] = await Promise.all([page.waitForEvent('download'), page.getByText('download JSON').click()]);
  expect(json.suggestedFilename()).toMatch(/facing30\.json$/);
  const doc = JSON.parse(readFileSync((await json.path())!, 'utf8'));
  expect(doc.format).toBe('burst-response');
  expect(doc.controls.facingDeg).toBe(30);
  expect(doc.result.frameCount).toBe(r.frameCount);
  expect(doc.result.recipient.poses.length).toBe(r.frameCount * 67);
  expect(new URL(doc.link).searchParams.get('facing')).toBe('30');

  const [bvh] = await Promise.all([page.waitForEvent('download'), page.getByText('download BVH (both characters)').click()]);
  expect(bvh.suggestedFilename()).toMatch(/facing30\.bvh$/);
  const text = readFileSync((await bvh.path())!, 'utf8');
  expect(text.startsWith('HIERARCHY')).toBe(true);
  expect(text).toContain(`Frames: ${r.frameCount}`);
  // both characters, every body
  expect(text).toContain('recipient_pelvis');
  expect(text).toContain('attacker_leftFoot');
  const hierarchy = text.slice(0, text.indexOf('MOTION'));
  let channels = 0;
  for (const m of hierarchy.matchAll(/CHANNELS (\d+)/g)) channels += Number(m[1]);
  // one line per frame after the MOTION, Frames and Frame Time lines, one number per channel
  const rows = text.slice(text.indexOf('MOTION')).trim().split('\n').slice(3);
  expect(rows.length).toBe(r.frameCount);
  for (const row of [rows[0]!, rows[rows.length - 1]!]) expect(row.trim().split(/\s+/).length).toBe(channels);
});

test('clicking a clip in the library plays it as the recipient, shift-clicking as the strike', async () => {
  const { page } = session;
  await page.goto(`${inject('burstUrl')}?facing=0&row=0`, { waitUntil: 'load' });
  const s = await waitReady(page, { responder: true });
  await page.locator('#library-list li[data-clip="humanoid3d_run"]').click();
  let r = await waitForResult(page, s.recomputeCount);
  expect(JSON.parse(r.key)[4]).toBe('humanoid3d_run');
  expect(new URL(page.url()).searchParams.get('recipient')).toBe('humanoid3d_run');
  expect(await page.locator('#library-list li.recipient').getAttribute('data-clip')).toBe('humanoid3d_run');
  const n = (await hookState(page)).recomputeCount;
  await page.locator('#library-list li[data-clip="humanoid3d_punch"]').click({ modifiers: ['Shift'] });
  r = await waitForResult(page, n);
  expect(JSON.parse(r.key)[3]).toBe('humanoid3d_punch');
  expect(await page.locator('[data-control="attackerClip"] select').inputValue()).toBe('humanoid3d_punch');
});
