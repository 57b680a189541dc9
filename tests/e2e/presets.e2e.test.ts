/**
 * One-click presets (issue 14, item 8): each button sets its scenario's controls, recomputes once,
 * and the result is the scenario it names: the strike lands, the knockdown falls (the pelvis under
 * FELL_PELVIS_HEIGHT), and the hard hit takes the recipient lower than the stumble does.
 */
import { afterAll, beforeAll, expect, inject, test } from 'vitest';
import { openBrowser, type BrowserSession } from './browser.ts';
import { hookState, waitForResult, waitReady } from './page-helpers.ts';
import { FELL_PELVIS_HEIGHT } from '../../src/core/response/types.ts';

let session: BrowserSession;

beforeAll(async () => {
  session = await openBrowser();
});

afterAll(async () => {
  await session?.close();
});

test('each preset is one click: its controls, one recompute, and the response it names', async () => {
  const { page, errors } = session;
  await page.goto(`${inject('burstUrl')}?row=0`, { waitUntil: 'load' });
  let s = await waitReady(page, { responder: true });
  const cases = [
    { id: 'knockdown', attacker: 'humanoid3d_kick', facing: 45 },
    { id: 'hard', attacker: 'humanoid3d_spinkick', facing: 90 },
    { id: 'stumble', attacker: 'humanoid3d_kick', facing: -90 },
    { id: 'behind', attacker: 'humanoid3d_kick', facing: 180 },
    { id: 'onetwo', attacker: 'humanoid3d_punch', facing: 0, second: true },
  ];
  const lowest: Record<string, number> = {};
  for (const c of cases) {
    const before = s.counts.started;
    await page.locator(`#presets button[data-preset="${c.id}"]`).click();
    let r = await waitForResult(page, s.recomputeCount);
    if (c.second) {
      // the strike, then its second blow: shown once, when both are in
      await page.waitForFunction((n) => (window.__burst?.counts.started ?? 0) >= n + 2 && !window.__burst!.busy, before, { timeout: 90_000 });
      r = (await hookState(page)).lastResult!;
    }
    s = await hookState(page);
    const key = JSON.parse(r.key);
    expect(key[0], c.id).toBe(c.facing);
    expect(key[3], c.id).toBe(c.attacker);
    expect(r.contact, c.id).toBe(true);
    lowest[c.id] = r.lowestRoot;
    // one computation per click, and one for a second blow
    expect(s.counts.started - before, c.id).toBe(c.second ? 2 : 1);
    // the second blow is a click hit of the link, and the response shown is the one after it
    const hitsInLink = new URL(page.url()).searchParams.getAll('hit');
    expect(hitsInLink.length, c.id).toBe(c.second ? 1 : 0);
    if (c.second) expect(r.key, c.id).toContain(hitsInLink[0]!);
    // the panel and the link show the preset
    expect(Number(await page.inputValue('[data-control="facingDeg"] input'))).toBe(c.facing);
    expect(new URL(page.url()).searchParams.get('attacker')).toBe(c.attacker);
  }
  expect(lowest.knockdown!).toBeLessThan(FELL_PELVIS_HEIGHT);
  expect(lowest.hard!).toBeLessThan(lowest.stumble! - 0.05);
  expect(errors).toEqual([]);
});
