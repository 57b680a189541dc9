/**
 * The ghosts of simulation 1 and simulation 2 (issue 14, item 5): the paper's Figure 1 in the 3D
 * view. With "show simulation 1" / "show simulation 2" on, a translucent figure of the recipient
 * as each physics pass moved it is drawn from the impact to the end of its pass and hidden outside
 * it; simulation 1 (the naive pass) parts from the response shown, which follows simulation 2;
 * switching a toggle off hides its ghost; the URL carries both toggles. Also takes
 * docs/demo-ghosts-1600x1000.png, both ghosts on during a transition.
 */
import { afterAll, beforeAll, expect, inject, test } from 'vitest';
import { openBrowser, type BrowserSession } from './browser.ts';
import { HARD_HIT_QUERY, holdAt, hookState, pixelChange, viewPixels, waitReady } from './page-helpers.ts';

let session: BrowserSession;

beforeAll(async () => {
  session = await openBrowser();
});

afterAll(async () => {
  await session?.close();
});

const PELVIS = 0;

function params(url: string): Record<string, string> {
  return Object.fromEntries(new URL(url).searchParams.entries());
}

const dist = (a: readonly number[], b: readonly number[]) => Math.hypot(a[0]! - b[0]!, a[1]! - b[1]!, a[2]! - b[2]!);

test('the simulation ghosts show each pass from the impact to its end, apart from the response; the toggles hide them and live in the URL', async () => {
  const { page, context, errors } = session;
  await page.setViewportSize({ width: 1280, height: 800 });
  // simulation 1 on from the link, simulation 2 switched on below with its checkbox
  await page.goto(`${inject('burstUrl')}?row=0&facing=0&sim1=1`, { waitUntil: 'load' });
  const s = await waitReady(page, { responder: true });
  expect(s.controls.showSim1).toBe(true);
  expect(s.controls.showSim2).toBe(false);
  const r = s.lastResult!;
  expect(r.contact).toBe(true);
  const fps = r.fps;
  const impact = Math.round(r.impactTime * fps), end = Math.round(r.transition!.end * fps);
  // the page asks for the passes: both from the impact, simulation 2 as long as the transition
  expect(r.simulations).toEqual({ fromFrame: impact, sim1Frames: expect.any(Number), sim2Frames: end - impact + 1 });
  const sim1End = impact + r.simulations!.sim1Frames - 1;
  expect(sim1End).toBeGreaterThan(end + 6);
  const at = (frame: number) => frame / fps;
  const state = async () => (await hookState(page)).simGhosts;
  const recipientPelvis = (t: number) => page.evaluate(({ t, b }) => window.__burst!.bodyPose('recipient', b, t)!.position, { t, b: PELVIS });

  await page.locator('[data-control="showSim2"] input').check();
  await page.waitForFunction(() => window.__burst!.controls.showSim2 === true);
  expect(params(page.url())).toMatchObject({ sim1: '1', sim2: '1' });

  // before the impact: neither ghost
  await holdAt(page, at(impact - 12));
  expect(await state()).toEqual({ sim1: null, sim2: null });
  const beforePixels = await viewPixels(page);
  expect(beforePixels.length).toBeGreaterThan(0);

  // at the impact, both start where the recipient is
  await holdAt(page, at(impact));
  let g = await state();
  expect(g.sim1).not.toBeNull();
  expect(g.sim2).not.toBeNull();
  const p0 = await recipientPelvis(at(impact));
  expect(dist(g.sim1!, p0)).toBeLessThan(0.02);
  expect(dist(g.sim2!, p0)).toBeLessThan(0.02);

  // at the end of the transition: both drawn; the naive pass has parted from the response shown,
  // which simulation 2 (blended into the found clip) stays nearer
  await holdAt(page, at(end));
  g = await state();
  expect(g.sim1).not.toBeNull();
  expect(g.sim2).not.toBeNull();
  const pEnd = await recipientPelvis(at(end));
  const off1 = dist(g.sim1!, pEnd), off2 = dist(g.sim2!, pEnd);
  expect(off1, `simulation 1's pelvis ${off1.toFixed(3)} m from the recipient's, simulation 2's ${off2.toFixed(3)} m`).toBeGreaterThan(0.05);
  expect(off2).toBeLessThan(off1);
  const both = await viewPixels(page);

  // after the hand-over: simulation 2 has ended, simulation 1 runs on for the search's window
  await holdAt(page, at(end + 6));
  g = await state();
  expect(g.sim2).toBeNull();
  expect(g.sim1).not.toBeNull();
  // simulation 1 to its last frame, and not after it
  await holdAt(page, at(sim1End));
  expect((await state()).sim1).not.toBeNull();
  if (sim1End + 2 < r.frameCount) {
    await holdAt(page, at(sim1End + 2));
    expect(await state()).toEqual({ sim1: null, sim2: null });
  }

  // off: simulation 1's ghost goes, and the picture loses it
  await page.locator('[data-control="showSim1"] input').uncheck();
  await holdAt(page, at(end));
  g = await state();
  expect(g.sim1).toBeNull();
  expect(g.sim2).not.toBeNull();
  expect(params(page.url())).toMatchObject({ sim1: '0', sim2: '1' });
  const oneOff = await viewPixels(page);
  expect(pixelChange(both, oneOff), 'pixels that changed when simulation 1 was hidden').toBeGreaterThan(0.002);
  await page.locator('[data-control="showSim2"] input').uncheck();
  await holdAt(page, at(end));
  expect(await state()).toEqual({ sim1: null, sim2: null });
  expect(params(page.url())).toMatchObject({ sim1: '0', sim2: '0' });

  // the link brings the toggles back
  const link = `${inject('burstUrl')}?row=0&facing=0&sim1=1&sim2=0`;
  const again = await context.newPage();
  again.on('pageerror', (e) => errors.push(String(e)));
  await again.goto(link, { waitUntil: 'load' });
  const s2 = await waitReady(again, { responder: true });
  expect(s2.controls.showSim1).toBe(true);
  expect(s2.controls.showSim2).toBe(false);
  await again.close();
  expect(errors).toEqual([]);
});

test('a screenshot at 1600x1000 with both ghosts during a transition (the hard hit) lands in docs/demo-ghosts-1600x1000.png', async () => {
  const { page, errors } = session;
  await page.setViewportSize({ width: 1600, height: 1000 });
  await page.goto(`${inject('burstUrl')}?${HARD_HIT_QUERY}&sim1=1&sim2=1`, { waitUntil: 'load' });
  const s = await waitReady(page, { responder: true });
  // the help opens on a first visit only (this test alone is one): the picture is of the fight
  if (await page.locator('#help').isVisible()) await page.locator('#help .help-close').click();
  const r = s.lastResult!;
  const t = Math.round(r.transition!.end * r.fps) / r.fps;
  await holdAt(page, t);
  // nearer than the whole response's framing, across the line between the two, so that the
  // ghosts read: the recipient's pelvis in the middle, seen from its side 4.3 m away
  const [rp, ap] = await page.evaluate((t) => [window.__burst!.bodyPose('recipient', 0, t)!.position, window.__burst!.bodyPose('attacker', 0, t)!.position], t);
  const lx = rp[0]! - ap[0]!, lz = rp[2]! - ap[2]!, ln = Math.hypot(lx, lz) || 1;
  const from: [number, number, number] = [rp[0]! - (lz / ln) * 4.3 - (lx / ln) * 1.2, 1.6, rp[2]! + (lx / ln) * 4.3 - (lz / ln) * 1.2];
  await page.evaluate(({ from, to }) => window.__burst!.lookAt(from, to), { from, to: [rp[0]! - (lx / ln) * 0.4, 0.7, rp[2]! - (lz / ln) * 0.4] as [number, number, number] });
  await holdAt(page, t);
  const g = (await hookState(page)).simGhosts;
  expect(g.sim1).not.toBeNull();
  expect(g.sim2).not.toBeNull();
  await page.screenshot({ path: 'docs/demo-ghosts-1600x1000.png' });
  expect(errors).toEqual([]);
});
