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

test('the deterministic elementary functions give the same bits in Chromium as in Node (Math\'s may not)', async () => {
  const { page } = session;
  const { transformSync } = await import('esbuild');
  const { readFileSync } = await import('node:fs');
  const src = readFileSync(new URL('../../src/core/motion/dmath.ts', import.meta.url), 'utf8');
  const js = transformSync(src, { loader: 'ts', format: 'iife', globalName: 'dm' }).code;
  // One program, run in both engines: a fixed sequence of arguments through each function, hashed.
  const probe = `${js}
    (() => {
      let s = 12345;
      const rnd = () => { s = (s * 1103515245 + 12345) % 2147483648; return s / 2147483648; };
      const fns = {
        sin: (x) => dm.dsin(x * 40 - 20), cos: (x) => dm.dcos(x * 40 - 20), atan2: (x) => dm.datan2(x - 0.5, rnd() - 0.5),
        acos: (x) => dm.dacos(2 * x - 1), asin: (x) => dm.dasin(2 * x - 1), exp: (x) => dm.dexp(20 * x - 10),
      };
      const out = {};
      for (const [k, f] of Object.entries(fns)) {
        s = 777;
        const buf = new Float64Array(20000);
        for (let i = 0; i < buf.length; i++) buf[i] = f(rnd());
        const u = new Uint32Array(buf.buffer);
        let h = 0;
        for (let i = 0; i < u.length; i++) h = (Math.imul(h, 31) + u[i]) >>> 0;
        out[k] = h;
      }
      return out;
    })()`;
  const inNode = (0, eval)(probe) as Record<string, number>;
  const inPage = (await page.evaluate(probe)) as Record<string, number>;
  expect(Object.keys(inNode)).toHaveLength(6);
  expect(inPage).toEqual(inNode);
});
