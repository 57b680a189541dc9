/**
 * The search's candidates in cost order (issue 14): the table lists them least cost first, each
 * once, and marks the chosen match, whose cost is the result's. Where the response passed over a
 * cheaper candidate (one that walks into the attacker or back against the blow), the chosen row
 * says so ("chosen: clears the attacker"). The scenarios are ones where that happens on the
 * shipped library (kick and spin kick at facing 135 on a walker).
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

test('candidates are listed in cost order with the chosen match marked, saying why when it is not the cheapest', async () => {
  const { page, errors } = session;
  await page.setViewportSize({ width: 1600, height: 1000 });
  let passedOver = 0;
  for (const attacker of ['humanoid3d_kick', 'humanoid3d_spinkick']) {
    await page.goto(`${inject('burstUrl')}?row=0&facing=135&attacker=${attacker}`, { waitUntil: 'load' });
    const s = await waitReady(page, { responder: true });
    const m = s.lastResult!.match!;
    const rows = await page.locator('#candidates tr[data-index]').evaluateAll((trs) => trs.map((tr) => ({
      clip: (tr.children[1] as HTMLElement).title,
      at: Number(tr.children[2]!.textContent),
      handover: Number(tr.children[3]!.textContent),
      cost: Number(tr.children[4]!.textContent),
      chosen: tr.classList.contains('chosen'),
      tag: tr.querySelector('.tag')?.textContent ?? null,
    })));
    expect(rows.length).toBe(1 + s.lastResult!.alternatives);
    // least cost first
    for (let i = 1; i < rows.length; i++) expect(rows[i]!.cost, `${attacker}: row ${i + 1}`).toBeGreaterThanOrEqual(rows[i - 1]!.cost);
    // each candidate once
    expect(new Set(rows.map((r) => `${r.clip}@${r.at}+${r.handover}`)).size).toBe(rows.length);
    // one chosen row: the result's match
    const chosen = rows.filter((r) => r.chosen);
    expect(chosen.length).toBe(1);
    expect(chosen[0]!.clip).toBe(m.clip);
    expect(chosen[0]!.at).toBeCloseTo(m.clipTime, 2);
    expect(chosen[0]!.cost).toBeCloseTo(m.distance, 1);
    const at = rows.indexOf(chosen[0]!);
    if (at > 0) {
      passedOver++;
      expect(chosen[0]!.tag).toBe('chosen: clears the attacker');
      expect(rows[0]!.cost).toBeLessThan(chosen[0]!.cost);
    } else {
      expect(chosen[0]!.tag).toBe('chosen');
    }
    // the breakdown is the chosen match's until a row is picked
    expect(await page.locator('#candidates .breakdown').innerText()).toContain('chosen match');
  }
  // at least one of the two passes over a cheaper candidate
  expect(passedOver).toBeGreaterThan(0);
  expect(errors).toEqual([]);
});
