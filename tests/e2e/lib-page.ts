/**
 * A small page that uses Burst as a game would, built by vite from the sources: `main.js` (its
 * text given by the test) may import 'burst', 'burst/three' and 'burst/shipped-library' (resolved
 * to src/) and three.js. A failure anywhere in the module, its top-level awaits included, sets
 * `window[key] = { ok: false, error }`, so the test's wait ends with the message. Served with the
 * cross-origin isolation headers (static-server.ts).
 */
import { copyFileSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { basename, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { build } from 'vite';
import { serveStatic, type StaticServer } from './static-server.ts';

export const repo = resolve(fileURLToPath(new URL('../..', import.meta.url)));

export interface LibPage {
  url: string;
  close(): Promise<void>;
}

/** Builds and serves the page; `files` are copied next to it (fetch them by their base name). */
export async function buildLibPage(main: string, key: string, files: string[] = []): Promise<LibPage> {
  const work = mkdtempSync(join(tmpdir(), 'burst-libpage-'));
  const report = `const f = (e) => { window.${key} = { ok: false, error: String((e && (e.stack || e.message)) || e) }; };` +
    " addEventListener('error', (e) => f(e.error || e)); addEventListener('unhandledrejection', (e) => f(e.reason));";
  writeFileSync(join(work, 'index.html'), `<!doctype html><html><head><link rel="icon" href="data:,"><script>${report}</script></head><body><script type="module" src="./main.js"></script></body></html>\n`);
  writeFileSync(join(work, 'main.js'), main);
  await build({
    configFile: false,
    root: work,
    base: './',
    logLevel: 'error',
    publicDir: false,
    resolve: {
      alias: [
        { find: /^burst\/three$/, replacement: join(repo, 'src/three/index.ts') },
        { find: /^burst\/shipped-library$/, replacement: join(repo, 'src/shipped-library.ts') },
        { find: /^burst$/, replacement: join(repo, 'src/index.ts') },
        { find: /^three(\/.*)?$/, replacement: join(repo, 'node_modules/three$1') },
      ],
    },
    build: { outDir: join(work, 'dist'), emptyOutDir: true, target: 'es2022', chunkSizeWarningLimit: 4000 },
  });
  for (const f of files) copyFileSync(f, join(work, 'dist', basename(f)));
  let server: StaticServer | undefined;
  try {
    server = await serveStatic(join(work, 'dist'));
  } catch (e) {
    rmSync(work, { recursive: true, force: true });
    throw e;
  }
  return {
    url: server.url,
    async close() {
      await server!.close();
      rmSync(work, { recursive: true, force: true });
    },
  };
}
