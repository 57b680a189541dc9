/**
 * The controls live in the URL: a link sets every control, the GUI shows them, a change updates
 * the address, and opening that address again reproduces the response exactly. Bad values in a
 * link are reported on the page and leave the defaults.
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

function params(url: string): Record<string, string> {
  return Object.fromEntries(new URL(url).searchParams.entries());
}

test('the URL round-trips the controls, and a link reproduces the response exactly', async () => {
  const { page, context, errors } = session;
  const query = {
    facing: '-45', delay: '0.2', friction: '0.8', distance: '0', strength: '1.2', impulse: '60', speed: '0.5',
    attacker: 'humanoid3d_punch', recipient: 'humanoid3d_walk', hold: '1', loop: '0', row: '0', sim1: '1', sim2: '0',
  };
  await page.goto(`${inject('burstUrl')}?${new URLSearchParams(query)}`, { waitUntil: 'load' });
  const s = await waitReady(page, { responder: true });
  expect(s.controls).toEqual({
    facingDeg: -45, delay: 0.2, friction: 0.8, distance: 0, strength: 1.2, hitImpulse: 60, speed: 0.5,
    attackerClip: 'humanoid3d_punch', recipientClip: 'humanoid3d_walk', hold: true, loop: false, showRow: false,
    showSim1: true, showSim2: false,
  });
  // the widgets show the link's values
  expect(Number(await page.inputValue('[data-control="facingDeg"] input'))).toBe(-45);
  expect(Number(await page.inputValue('[data-control="friction"] input'))).toBe(0.8);
  expect(await page.locator('[data-control="attackerClip"] select').inputValue()).toBe('humanoid3d_punch');
  // the page's address holds every control
  expect(params(page.url())).toEqual(query);

  await typeControl(page, 'delay', 0.3);
  const r = await waitForResult(page, s.recomputeCount);
  const link = page.url();
  expect(params(link).delay).toBe('0.3');
  await page.goto('about:blank');

  const again = await context.newPage();
  again.on('pageerror', (e) => errors.push(String(e)));
  await again.goto(link, { waitUntil: 'load' });
  const s2 = await waitReady(again, { responder: true });
  expect(s2.controls).toEqual({ ...s.controls, delay: 0.3 });
  expect(s2.lastResult!.key).toBe(r.key);
  expect(s2.lastResult!.recipientHash).toBe(r.recipientHash);
  expect(s2.lastResult!.match).toEqual(r.match);
  await again.close();
  expect(errors).toEqual([]);
});

test('bad values in a link are reported on the page and leave the defaults', async () => {
  const { page } = session;
  await page.goto(`${inject('burstUrl')}?facing=abc&delay=7&recipient=no_such_clip&row=0`, { waitUntil: 'load' });
  const s = await waitReady(page);
  expect(s.controls.facingDeg).toBe(0);
  expect(s.controls.delay).toBe(0.15);
  expect(s.controls.recipientClip).not.toBe('no_such_clip');
  expect(s.library).toContain(s.controls.recipientClip);
  const shown = await page.locator('#library-errors').innerText();
  expect(shown).toContain('Burst.URL: facing=abc: not a number');
  expect(shown).toContain('Burst.URL: delay=7: outside [0, 0.5] s');
  expect(shown).toContain('recipient=no_such_clip: no such clip');
  expect((await hookState(page)).errors.length).toBe(3);
});
