/**
 * Click-to-hit (issue 14, item 6): a click on a body of the recipient strikes it there
 * (respondToImpulse, along the view direction, as hard as the "click hit" control says). The
 * response plays from the struck frame on, the frames before it are the strike's as they were,
 * the link holds the hit and opening it computes the same motion bit for bit; the hit's own
 * simulation passes show as ghosts from the struck frame; an orbit drag over a body strikes nothing.
 */
import { afterAll, beforeAll, expect, inject, test } from 'vitest';
import { openBrowser, type BrowserSession } from './browser.ts';
import { holdAt, hookState, waitForResult, waitReady } from './page-helpers.ts';

let session: BrowserSession;

beforeAll(async () => {
  session = await openBrowser();
});

afterAll(async () => {
  await session?.close();
});

const CHEST = 2;
const PELVIS = 0;

test('a click on the recipient\'s chest strikes it there; the link reproduces the hit', async () => {
  const { page, context, errors } = session;
  await page.setViewportSize({ width: 1280, height: 800 });
  await page.goto(`${inject('burstUrl')}?row=0&impulse=120`, { waitUntil: 'load' });
  const s = await waitReady(page, { responder: true });
  const base = s.lastResult!;
  expect(base.contact).toBe(true);
  // after the strike's transition: the recipient is back on a clip (the hand-back's)
  const t = Math.min(base.transition!.end + 0.2, (base.frameCount - 1) / base.fps - 1.2);
  await holdAt(page, t);
  const before = await page.evaluate(({ t, p }) => ({
    chest: window.__burst!.bodyPose('recipient', 2, t)!.position,
    early: window.__burst!.bodyPose('recipient', p, t - 0.3)!.position,
    later: window.__burst!.bodyPose('recipient', p, t + 1)!.position,
  }), { t, p: PELVIS });

  // an orbit drag that starts on the chest strikes nothing
  const at = (await page.evaluate((p) => window.__burst!.screenOf(p as [number, number, number]), before.chest))!;
  const requested = (await hookState(page)).counts.requested;
  await page.mouse.move(at[0], at[1]);
  await page.mouse.down();
  await page.mouse.move(at[0] + 40, at[1] + 5, { steps: 4 });
  await page.mouse.up();
  await page.waitForTimeout(300);
  expect((await hookState(page)).counts.requested).toBe(requested);
  expect((await hookState(page)).clickHits).toBe(0);
  // the drag turned the camera (and its damping carries on a little): let it stop
  await page.waitForTimeout(1500);
  await holdAt(page, t);
  const at2 = (await page.evaluate((p) => window.__burst!.screenOf(p as [number, number, number]), before.chest))!;

  const n = (await hookState(page)).recomputeCount;
  await page.mouse.click(at2[0], at2[1]);
  const r = await waitForResult(page, n);
  const h = await hookState(page);
  expect(h.clickHits).toBe(1);
  // the strike's key with the hit appended
  expect(JSON.parse(r.key).slice(0, -1)).toEqual(JSON.parse(base.key));
  expect(r.recipientHash).not.toBe(base.recipientHash);
  // the hit lands on the frame that was shown, and starts a transition there
  expect(Math.abs(r.impactTime - t)).toBeLessThan(0.5 / base.fps + 1e-6);
  expect(r.transition!.start).toBeCloseTo(r.impactTime, 6);
  expect(r.match).not.toBeNull();
  expect(h.status.text).toMatch(/120 N s hit on the chest/);
  // the link names the hit: frame, body 2 (chest), point, impulse of 120 N s
  const hit = new URL(page.url()).searchParams.get('hit')!;
  const v = hit.split(',').map(Number);
  expect(v[1]).toBe(CHEST);
  expect(Math.hypot(v[5]!, v[6]!, v[7]!)).toBeGreaterThan(119);
  expect(Math.hypot(v[5]!, v[6]!, v[7]!)).toBeLessThan(121);
  // mostly horizontal, as the view looks
  expect(Math.abs(v[6]!)).toBeLessThan(0.3 * Math.hypot(v[5]!, v[7]!));

  const after = await page.evaluate(({ t, p }) => ({
    early: window.__burst!.bodyPose('recipient', p, t - 0.3)!.position,
    later: window.__burst!.bodyPose('recipient', p, t + 1)!.position,
  }), { t, p: PELVIS });
  // before the hit: the strike's frames unchanged; a second after it, the pelvis is elsewhere
  for (let k = 0; k < 3; k++) expect(after.early[k]).toBe(before.early[k]);
  const moved = Math.hypot(after.later[0]! - before.later[0]!, after.later[2]! - before.later[2]!);
  expect(moved).toBeGreaterThan(0.15);
  // it moved along the blow, not against it
  const along = ((after.later[0]! - before.later[0]!) * v[5]! + (after.later[2]! - before.later[2]!) * v[7]!) / Math.hypot(v[5]!, v[7]!);
  expect(along).toBeGreaterThan(0);

  // the hit's own simulation passes come with it, from the struck frame, and show as ghosts
  const hitFrame = Math.round(r.impactTime * base.fps);
  expect(r.simulations).toEqual({ fromFrame: hitFrame, sim1Frames: expect.any(Number), sim2Frames: Math.round((r.transition!.end - r.transition!.start) * base.fps) + 1 });
  await page.locator('[data-control="showSim2"] input').check();
  await holdAt(page, (r.transition!.start + r.transition!.end) / 2);
  expect((await hookState(page)).simGhosts.sim2, 'simulation 2 of the hit, mid-transition').not.toBeNull();
  await holdAt(page, Math.max(0, r.impactTime - 0.2));
  expect((await hookState(page)).simGhosts.sim2, 'before the hit').toBeNull();

  // the link computes the same response, bit for bit
  const link = page.url();
  const again = await context.newPage();
  again.on('pageerror', (e) => errors.push(String(e)));
  await again.goto(link, { waitUntil: 'load' });
  const s2 = await waitReady(again, { responder: true });
  expect(s2.clickHits).toBe(1);
  expect(s2.lastResult!.key).toBe(r.key);
  expect(s2.lastResult!.recipientHash).toBe(r.recipientHash);
  expect(s2.lastResult!.match).toEqual(r.match);
  await again.close();

  // a change of the strike forgets the hit
  const n2 = (await hookState(page)).recomputeCount;
  await page.evaluate(() => window.__burst!.setControl('delay', 0.2));
  const r3 = await waitForResult(page, n2);
  expect(JSON.parse(r3.key)[1]).toBe(0.2);
  expect((await hookState(page)).clickHits).toBe(0);
  expect(new URL(page.url()).searchParams.get('hit')).toBeNull();
  expect(errors).toEqual([]);
});
