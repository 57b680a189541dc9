/**
 * The README's demo command serves the same page: vite's dev server (what `npm start` runs after
 * set-up) on a free port, opened in Chromium, draws the scene and computes a response.
 */
import { spawn, type ChildProcess } from 'node:child_process';
import { createServer } from 'node:net';
import { afterAll, beforeAll, expect, test } from 'vitest';
import { canvasStats, openBrowser, type BrowserSession } from './browser.ts';
import { waitReady } from './page-helpers.ts';

function freePort(): Promise<number> {
  return new Promise((resolve, reject) => {
    const srv = createServer();
    srv.once('error', reject);
    srv.listen(0, '127.0.0.1', () => {
      const port = (srv.address() as { port: number }).port;
      srv.close(() => resolve(port));
    });
  });
}

let server: ChildProcess | undefined;
let url = '';
let session: BrowserSession;

beforeAll(async () => {
  const port = await freePort();
  // The demo command's server, with the same configuration (vite.config.ts), on a port of its own.
  server = spawn('npx', ['vite', '--port', String(port), '--strictPort', '--host', '127.0.0.1'], { stdio: ['ignore', 'ignore', 'inherit'], detached: true });
  url = `http://127.0.0.1:${port}/`;
  const until = Date.now() + 60_000;
  for (;;) {
    try {
      const r = await fetch(url);
      if (r.ok) {
        expect(r.headers.get('cross-origin-opener-policy')).toBe('same-origin');
        break;
      }
    } catch {
      // not up yet
    }
    if (Date.now() > until) throw new Error(`e2e: the dev server did not answer at ${url}`);
    await new Promise((r) => setTimeout(r, 250));
  }
  session = await openBrowser();
});

afterAll(async () => {
  await session?.close();
  if (server?.pid !== undefined) {
    try {
      process.kill(-server.pid, 'SIGTERM');
    } catch {
      // already gone
    }
  }
});

test('the demo command serves the page: it draws, responds, and logs no errors', async () => {
  const { page, errors } = session;
  await page.goto(url, { waitUntil: 'load' });
  const s = await waitReady(page, { responder: true, timeout: 150_000 });
  expect(s.lastResult?.contact).toBe(true);
  const stats = await canvasStats(page);
  expect(stats.colours).toBeGreaterThan(5);
  expect(stats.nonBackground).toBeGreaterThan(0.05);
  expect(errors).toEqual([]);
});
