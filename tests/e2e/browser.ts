/**
 * Debian's Chromium under playwright-core, with a fresh profile, for the browser suite. No browser
 * is downloaded: the executable is the system's /usr/bin/chromium (override with BURST_CHROMIUM).
 */
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium, type BrowserContext, type Page } from 'playwright-core';

export interface BrowserSession {
  context: BrowserContext;
  page: Page;
  /** Console errors and uncaught page errors seen so far, in order. */
  errors: string[];
  close(): Promise<void>;
}

export async function openBrowser(): Promise<BrowserSession> {
  const profile = mkdtempSync(join(tmpdir(), 'burst-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.BURST_CHROMIUM ?? '/usr/bin/chromium',
    headless: true,
    viewport: { width: 1280, height: 800 },
    args: [
      '--no-sandbox',
      '--disable-gpu',
      '--disable-background-networking',
      '--disable-component-update',
      '--disable-sync',
      '--no-first-run',
      '--disable-quic',
      // WebGL without a GPU: ANGLE over SwiftShader.
      '--use-angle=swiftshader',
      '--enable-unsafe-swiftshader',
    ],
  });
  const page = context.pages()[0] ?? (await context.newPage());
  const errors: string[] = [];
  page.on('console', (msg) => {
    if (msg.type() === 'error') errors.push(msg.text());
  });
  page.on('pageerror', (err) => errors.push(String(err)));
  return {
    context,
    page,
    errors,
    async close() {
      await context.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

/**
 * Reads the page's WebGL canvas back as pixels and returns how many distinct colours it holds and
 * the fraction of pixels that differ from the most common one: a blank canvas has one colour.
 */
export async function canvasStats(page: Page): Promise<{ width: number; height: number; colours: number; nonBackground: number }> {
  return page.evaluate(() => {
    const src = document.querySelector('#viewport canvas') as HTMLCanvasElement | null;
    if (!src) throw new Error('no canvas in #viewport');
    const w = 256;
    const h = Math.max(1, Math.round((src.height / src.width) * w));
    const c = document.createElement('canvas');
    c.width = w;
    c.height = h;
    const ctx = c.getContext('2d')!;
    ctx.drawImage(src, 0, 0, w, h);
    const data = ctx.getImageData(0, 0, w, h).data;
    const counts = new Map<number, number>();
    for (let i = 0; i < data.length; i += 4) {
      const key = (data[i]! << 16) | (data[i + 1]! << 8) | data[i + 2]!;
      counts.set(key, (counts.get(key) ?? 0) + 1);
    }
    let top = 0;
    for (const n of counts.values()) top = Math.max(top, n);
    return { width: src.width, height: src.height, colours: counts.size, nonBackground: 1 - top / (w * h) };
  });
}
