/**
 * The build is a static site that any static server can serve: the suite's build, passed through
 * a bare Node server that sends only a content type (no cross-origin isolation headers, so no
 * SharedArrayBuffer), still draws and computes responses.
 */
import { createServer, type Server } from 'node:http';
import { afterAll, beforeAll, expect, inject, test } from 'vitest';
import { canvasStats, openBrowser, type BrowserSession } from './browser.ts';
import { waitReady } from './page-helpers.ts';

let server: Server;
let url = '';
let session: BrowserSession;

beforeAll(async () => {
  const origin = inject('burstUrl');
  server = createServer((req, res) => {
    void fetch(new URL(req.url ?? '/', origin)).then(
      async (r) => {
        res.writeHead(r.status, { 'Content-Type': r.headers.get('content-type') ?? 'application/octet-stream' });
        res.end(Buffer.from(await r.arrayBuffer()));
      },
      () => res.writeHead(502).end(),
    );
  });
  await new Promise<void>((resolve) => server.listen(0, '127.0.0.1', resolve));
  const address = server.address();
  if (!address || typeof address === 'string') throw new Error('e2e: no port for the plain server');
  url = `http://127.0.0.1:${address.port}/`;
  session = await openBrowser();
});

afterAll(async () => {
  await session?.close();
  await new Promise((resolve) => server?.close(resolve));
});

test('the built site served without COOP/COEP headers draws and responds', async () => {
  const { page, errors } = session;
  await page.goto(`${url}?facing=30&row=0`, { waitUntil: 'load' });
  const s = await waitReady(page, { responder: true });
  expect(await page.evaluate(() => crossOriginIsolated)).toBe(false);
  expect(s.lastResult?.contact).toBe(true);
  expect(s.lastResult?.frameCount).toBeGreaterThan(10);
  const stats = await canvasStats(page);
  expect(stats.colours).toBeGreaterThan(5);
  expect(errors).toEqual([]);
});
