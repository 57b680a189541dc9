/**
 * Builds the page (vite build, into a fresh temporary folder so that concurrent runs never share
 * one) and serves the build on a free localhost port for the browser suite; tests read the URL with
 * inject('burstUrl').
 */
import { spawnSync } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type { TestProject } from 'vitest/node';
import { serveStatic, type StaticServer } from './static-server.ts';

let server: StaticServer | undefined;
let outDir: string | undefined;

export async function setup(project: TestProject): Promise<void> {
  outDir = mkdtempSync(join(tmpdir(), 'burst-site-'));
  const build = spawnSync('npx', ['vite', 'build', '--logLevel', 'warn', '--outDir', outDir, '--emptyOutDir'], { stdio: 'inherit' });
  if (build.status !== 0) throw new Error('e2e: vite build failed');
  server = await serveStatic(outDir);
  project.provide('burstUrl', server.url);
}

export async function teardown(): Promise<void> {
  await server?.close();
  if (outDir) rmSync(outDir, { recursive: true, force: true });
}

declare module 'vitest' {
  export interface ProvidedContext {
    burstUrl: string;
  }
}
