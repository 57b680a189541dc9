/**
 * The same physics scenario in Node, in a Chromium page and in a Web Worker gives bit-identical
 * numbers (physicsFingerprint hashes every pose, velocity and body transform). The wrapper is
 * bundled for the browser with esbuild (vite's own dependency) and loads the module from its bytes.
 */
import { existsSync, readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { build } from 'esbuild';
import { chromium } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { physicsFingerprint } from '../../src/core/physics/index.ts';
import { physics, WASM_PATH } from './load.ts';

const CHROMIUM = '/usr/bin/chromium';
const entry = fileURLToPath(new URL('../../src/core/physics/index.ts', import.meta.url));

describe.skipIf(!existsSync(CHROMIUM))('in the browser', () => {
  it('page and worker compute the fingerprint Node computes', async () => {
    const node = physicsFingerprint(await physics());
    const bundle = await build({
      stdin: {
        contents: `import { loadPhysics, physicsFingerprint } from ${JSON.stringify(entry)};
globalThis.runFingerprint = async (b64) => {
  const bin = atob(b64), bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
  return physicsFingerprint(await loadPhysics(bytes));
};`,
        resolveDir: fileURLToPath(new URL('.', import.meta.url)),
        loader: 'ts',
      },
      bundle: true,
      format: 'iife',
      write: false,
      external: ['node:*'],
      logLevel: 'silent',
    });
    const src = bundle.outputFiles[0]!.text;
    const b64 = readFileSync(WASM_PATH).toString('base64');
    const browser = await chromium.launch({ executablePath: CHROMIUM, args: ['--no-sandbox'] });
    try {
      const page = await browser.newPage();
      await page.setContent('<html><body></body></html>');
      await page.addScriptTag({ content: src });
      const inPage = await page.evaluate((b) => (globalThis as unknown as { runFingerprint(b: string): Promise<string> }).runFingerprint(b), b64);
      const inWorker = await page.evaluate(
        async ({ code, b }) => {
          const blob = new Blob([`${code}\nonmessage = async (e) => postMessage(await globalThis.runFingerprint(e.data));`], { type: 'text/javascript' });
          const w = new Worker(URL.createObjectURL(blob));
          return await new Promise<string>((resolve) => {
            w.onmessage = (e) => resolve(e.data as string);
            w.postMessage(b);
          });
        },
        { code: src, b: b64 },
      );
      expect(node).toMatch(/^[0-9a-f]{16}$/);
      expect(inPage).toBe(node);
      expect(inWorker).toBe(node);
    } finally {
      await browser.close();
    }
  });
});
