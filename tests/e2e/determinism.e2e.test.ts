/**
 * Determinism across runtimes: the page (physics and search in its workers, in Chromium) and Node
 * (the same library in-process) give the same response to the same link, to the last bit of every
 * pose.
 */
import { afterAll, beforeAll, expect, inject, test } from 'vitest';
import { hashBytes } from '../../src/app/hook.ts';
import { createResponder, loadShippedLibrary } from '../../src/node.ts';
import { openBrowser, type BrowserSession } from './browser.ts';
import { waitReady } from './page-helpers.ts';

let session: BrowserSession;

beforeAll(async () => {
  session = await openBrowser();
});

afterAll(async () => {
  await session?.close();
});

test('the page and Node give bit-identical responses to the same scenario', async () => {
  const { page } = session;
  const scenario = { attackerClip: 'humanoid3d_punch', recipientClip: 'humanoid3d_walk', facingDeg: 100, delay: 0.2, friction: 0.7, strength: 1.1 };
  const query = new URLSearchParams({
    facing: '100', delay: '0.2', friction: '0.7', strength: '1.1', distance: '0',
    attacker: scenario.attackerClip, recipient: scenario.recipientClip, row: '0',
  });
  await page.goto(`${inject('burstUrl')}?${query}`, { waitUntil: 'load' });
  const onPage = (await waitReady(page, { responder: true })).lastResult!;

  const responder = createResponder({ library: await loadShippedLibrary() });
  try {
    const r = await responder.respond(scenario);
    expect(onPage.frameCount).toBe(r.frameCount);
    expect(onPage.match?.clip).toBe(r.match?.clip);
    expect(onPage.match?.clipTime).toBe(r.match?.clipTime);
    expect(onPage.recipientHash).toBe(hashBytes(r.recipient.poses));
  } finally {
    responder.free();
  }
});
