/**
 * Warm start in a page: how long Responder.ready() takes, and the first response after it over the
 * second (the same scene twice), in Debian's Chromium on the packaged library (tests/e2e/lib-page.ts).
 * ready() loads the physics module in its worker, builds the search database in the other and
 * computes two small responses; without it the first hit of a page paid for all of that (0.9 to
 * 2.4 s, 2.7 to 3 times the second). Three pages, each a fresh responder; the ratio is the figure
 * (the machine's speed cancels out), medians quoted.
 */
import { openBrowser } from '../tests/e2e/browser.ts';
import { buildLibPage } from '../tests/e2e/lib-page.ts';
import { WARM_START_SCRIPT } from '../tests/e2e/warm-start-page.ts';

const MAIN = `${WARM_START_SCRIPT}responder.free();
window.__ready = { readyMs, firstMs, secondMs };
`;

function median(xs: number[]): number {
  const s = [...xs].sort((a, b) => a - b);
  return s.length ? (s[(s.length - 1) >> 1]! + s[s.length >> 1]!) / 2 : 0;
}
const round = (v: number, d = 1) => Math.round(v * 10 ** d) / 10 ** d;

export default async function readyBench(): Promise<object> {
  const built = await buildLibPage(MAIN, '__ready');
  const session = await openBrowser();
  try {
    const runs: { readyMs: number; firstMs: number; secondMs: number }[] = [];
    for (let i = 0; i < 3; i++) {
      await session.page.goto(built.url, { waitUntil: 'load' });
      await session.page.waitForFunction(() => (window as unknown as { __ready?: unknown }).__ready !== undefined, undefined, { timeout: 120_000 });
      runs.push(await session.page.evaluate(() => (window as unknown as { __ready: { readyMs: number; firstMs: number; secondMs: number } }).__ready));
    }
    return {
      pages: runs.length,
      readyMs: round(median(runs.map((r) => r.readyMs))),
      firstMs: round(median(runs.map((r) => r.firstMs))),
      secondMs: round(median(runs.map((r) => r.secondMs))),
      firstOverSecond: round(median(runs.map((r) => r.firstMs / r.secondMs)), 2),
      target: 'firstOverSecond near 1 (2.7 to 3 before the warm-up)',
    };
  } finally {
    await session.close();
    await built.close();
  }
}
