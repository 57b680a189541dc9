/**
 * A slider drag coalesces (issue 14, item 9): the page sends the responder one computation at a
 * time and keeps only the latest change waiting, so a long drag computes what it can keep up with
 * and ends on the value the slider ends on. Counted where the requests leave the page: every
 * message posted to a worker, and every answer.
 */
import { afterAll, beforeAll, expect, inject, test } from 'vitest';
import { openBrowser, type BrowserSession } from './browser.ts';
import { hookState, waitForResult, waitReady } from './page-helpers.ts';

let session: BrowserSession;

beforeAll(async () => {
  session = await openBrowser();
});

afterAll(async () => {
  await session?.close();
});

interface Traffic {
  /** Facing of each respond message posted to a worker, in order. */
  sent: number[];
  answered: number;
  /** Most respond messages posted and not yet answered, at any moment. */
  maxOutstanding: number;
  /** Respond messages whose facing was not the slider's at the moment they were posted. */
  notLatest: number;
}

test('one slider drag: at most one computation in flight and one waiting, ending on the final value', async () => {
  const { page, errors } = session;
  await page.addInitScript(() => {
    const w = window as unknown as { __traffic: Traffic & { open: Set<number> } };
    w.__traffic = { sent: [], answered: 0, maxOutstanding: 0, notLatest: 0, open: new Set() };
    const t = w.__traffic;
    // listen to every worker before the page does, so an answer is counted before the page can send the next request
    const Base = window.Worker;
    window.Worker = class extends Base {
      constructor(url: string | URL, options?: WorkerOptions) {
        super(url, options);
        this.addEventListener('message', (e: MessageEvent) => {
          const id = (e.data as { id?: number } | null)?.id;
          if (typeof id === 'number' && t.open.delete(id)) t.answered++;
        });
      }
      override postMessage(m: unknown, ...rest: unknown[]): void {
        const msg = m as { type?: string; id?: number; scenario?: { facingDeg: number } } | null;
        if (msg && msg.type === 'respond' && typeof msg.id === 'number') {
          t.sent.push(msg.scenario!.facingDeg);
          // what waited was the latest change: the request leaving now is what the slider shows now
          if (msg.scenario!.facingDeg !== window.__burst?.controls.facingDeg) t.notLatest++;
          t.open.add(msg.id);
          t.maxOutstanding = Math.max(t.maxOutstanding, t.open.size);
        }
        (super.postMessage as (...a: unknown[]) => void)(m, ...rest);
      }
    };
  });
  await page.goto(`${inject('burstUrl')}?row=0&facing=0`, { waitUntil: 'load' });
  const s0 = await waitReady(page, { responder: true });
  const before = await page.evaluate(() => (window as unknown as { __traffic: Traffic }).__traffic.sent.length);

  // a drag of 30 steps, 40 ms apart, from 0 degrees (the middle) to 3/4 of the way to +180
  const slider = page.locator('[data-control="facingDeg"] .lil-slider').first();
  const box = (await slider.boundingBox())!;
  const y = box.y + box.height / 2;
  await page.mouse.move(box.x + 0.5 * box.width, y);
  await page.mouse.down();
  for (let k = 1; k <= 30; k++) {
    await page.mouse.move(box.x + (0.5 + (0.375 * k) / 30) * box.width, y);
    await page.waitForTimeout(40);
  }
  await page.mouse.up();
  const atUp = await page.evaluate(() => (window as unknown as { __traffic: Traffic }).__traffic.sent.length);
  const r = await waitForResult(page, s0.recomputeCount);
  const s1 = await hookState(page);
  const traffic = await page.evaluate(() => {
    const t = (window as unknown as { __traffic: Traffic }).__traffic;
    return { sent: t.sent, answered: t.answered, maxOutstanding: t.maxOutstanding, notLatest: t.notLatest };
  });
  const final = Number(new URL(page.url()).searchParams.get('facing'));
  const changes = s1.counts.requested - s0.counts.requested;
  const sent = traffic.sent.slice(before);

  // the drag changed the value many times; fewer computations went to the workers (how many fewer
  // is the response's speed against the drag's: 16 of 31 once the scene placement got faster, so
  // no ratio is asserted, only that changes made while one computed were passed over)
  expect(final).toBeGreaterThan(90);
  expect(changes).toBeGreaterThanOrEqual(12);
  expect(sent.length).toBeLessThan(changes);
  // never two at once, and what waited was always the latest change
  expect(traffic.maxOutstanding).toBe(1);
  expect(traffic.notLatest).toBe(0);
  // after the mouse is up at most one more starts, the latest value, which is the one shown
  expect(traffic.sent.length - atUp).toBeLessThanOrEqual(1);
  expect(sent[sent.length - 1]).toBe(final);
  expect(JSON.parse(r.key)[0]).toBe(final);
  // every computation that started was answered, and each was shown or dropped as stale
  expect(traffic.answered).toBe(traffic.sent.length);
  // (a response that comes back while the slider still shows its value is shown, not stale: with
  // a fast responder and a slow drag that happens mid-drag, 3 of them in one CI run)
  const shown = s1.counts.shown - s0.counts.shown;
  expect(shown).toBeGreaterThanOrEqual(1);
  expect(shown + s1.counts.stale - s0.counts.stale).toBe(sent.length);
  expect(errors).toEqual([]);
});
