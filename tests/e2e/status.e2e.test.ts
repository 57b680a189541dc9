/**
 * The status line in plain words (issue 14, item 7): where a hit landed the recipient and after
 * how long a transition, no jargon; a miss says why and suggests a distance that does land; the
 * strike list holds only clips with a detected strike.
 */
import { afterAll, beforeAll, expect, inject, test } from 'vitest';
import { openBrowser, type BrowserSession } from './browser.ts';
import { hookState, typeControl, waitForResult, waitReady } from './page-helpers.ts';

let session: BrowserSession;

beforeAll(async () => {
  session = await openBrowser();
});

afterAll(async () => {
  await session?.close();
});

test('a hit is told in plain words: when it landed, the clip the recipient landed on and the transition', async () => {
  const { page, errors } = session;
  await page.goto(`${inject('burstUrl')}?row=0`, { waitUntil: 'load' });
  const s = await waitReady(page, { responder: true });
  const r = s.lastResult!;
  const text = await page.locator('#status').innerText();
  const m = text.match(/^the kick hit at (\d+\.\d\d) s: the recipient (?:was knocked down and )?landed on (\S+) at (\d+\.\d\d) s after a (\d+\.\d\d) s transition/);
  expect(m).not.toBeNull();
  // the words say what the result holds
  expect(Number(m![1])).toBeCloseTo(r.impactTime, 2);
  expect(r.match!.clip.endsWith(m![2]!)).toBe(true);
  expect(Number(m![3])).toBeCloseTo(r.match!.clipTime, 2);
  expect(Number(m![4])).toBeCloseTo(r.transition!.end - r.transition!.start, 2);
  // no jargon on the line itself (the figures are on hover)
  for (const word of ['sim 1', 'seam', 'rad/s', 'm/s', 'blend']) expect(text).not.toContain(word);
  expect(await page.locator('#status').getAttribute('title')).toContain('simulation 1');
  expect(errors).toEqual([]);
});

test('a miss says why and suggests a distance, and that distance lands the strike', async () => {
  const { page, errors } = session;
  await page.goto(`${inject('burstUrl')}?row=0&distance=2.5`, { waitUntil: 'load' });
  const s = await waitReady(page, { responder: true });
  expect(s.lastResult!.contact).toBe(false);
  const text = await page.locator('#status').innerText();
  expect(text).toMatch(/^the kick missed: at 2\.50 m apart the right foot stops \d\.\d\d m short of the recipient; try a distance of (\d\.\d\d) m/);
  const d = s.status.suggestedDistance!;
  expect(text).toContain(`try a distance of ${d.toFixed(2)} m`);
  expect(d).toBeGreaterThan(0.3);
  expect(d).toBeLessThan(2.5);
  expect(await page.locator('#candidates').innerText()).toContain('the strike missed');
  await typeControl(page, 'distance', d);
  const r = await waitForResult(page, s.recomputeCount);
  expect(JSON.parse(r.key)[5]).toBe(d);
  expect(r.contact).toBe(true);
  expect(await page.locator('#status').innerText()).toMatch(/^the kick hit at /);
  expect(errors).toEqual([]);
});

test('the strike list holds the clips with a strike: kicks and punches, not walks, runs or crawls', async () => {
  const { page } = session;
  await page.goto(`${inject('burstUrl')}?row=0`, { waitUntil: 'load' });
  // the first response must be shown before the shift-click: a result arriving after it writes the
  // status line over the refusal (what failed a fresh-clone CI run twice)
  const s = await waitReady(page, { responder: true });
  const options = await page.locator('[data-control="attackerClip"] select option').allTextContents();
  for (const name of ['humanoid3d_kick', 'humanoid3d_kick (mirrored)', 'humanoid3d_spinkick', 'humanoid3d_punch']) expect(options).toContain(name);
  for (const name of ['humanoid3d_walk', 'humanoid3d_run', 'humanoid3d_crawl', 'walker/0walk_forward', 'humanoid3d_getup_faceup']) expect(options).not.toContain(name);
  expect(options.length).toBeLessThan(s.library.length / 2);
  // every clip is still a recipient
  expect(await page.locator('[data-control="recipientClip"] select option').count()).toBe(s.library.length);
  // shift-clicking a walk in the library does not make it the strike, and says why
  await page.locator('#library-list li[data-clip="humanoid3d_walk"]').click({ modifiers: ['Shift'] });
  expect((await hookState(page)).controls.attackerClip).toBe('humanoid3d_kick');
  // the status line says so once the page has handled the click
  await expect.poll(() => page.locator('#status').innerText(), { timeout: 10_000 }).toContain('walk has no strike');
});
