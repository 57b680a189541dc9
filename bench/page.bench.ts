/**
 * The demo page's main thread while it recomputes: the built page (vite build) in Debian's
 * Chromium (tests/e2e/browser.ts), the facing typed in nine times, each time waiting for the
 * response. Per recompute: the longest script the main thread ran (long-animation-frame
 * attribution, so only frames over 50 ms report scripts), the longest main-thread task
 * (longtask), how often a 5 ms timer ran during the computation and its longest wait (the main
 * thread busy), the longest gap between two animation frames, and the computation's length. The Figure 2 strip is off (row=0): its eight software-rendered views
 * (SwiftShader, no GPU) make the compositor wait, which is not the page's script.
 */
import { spawnSync } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import { loadavg, tmpdir } from 'node:os';
import { join } from 'node:path';
import { openBrowser } from '../tests/e2e/browser.ts';
import { hookState, typeControl, waitForResult, waitReady } from '../tests/e2e/page-helpers.ts';
import { serveStatic } from '../tests/e2e/static-server.ts';

interface Seen {
  computes: { ticks: number; ms: number; maxGapMs: number; maxFrameGapMs: number }[];
  tasks: { at: number; ms: number }[];
  scripts: { at: number; ms: number; what: string }[];
}

function median(xs: number[]): number {
  const s = [...xs].sort((a, b) => a - b);
  return s.length ? (s[(s.length - 1) >> 1]! + s[s.length >> 1]!) / 2 : 0;
}
const round = (v: number) => Math.round(v * 10) / 10;

export default async function pageBench(): Promise<object> {
  const site = mkdtempSync(join(tmpdir(), 'burst-bench-site-'));
  const build = spawnSync('npx', ['vite', 'build', '--logLevel', 'error', '--outDir', site, '--emptyOutDir'], { stdio: ['ignore', 'ignore', 'inherit'] });
  if (build.status !== 0) throw new Error('page bench: vite build failed');
  const server = await serveStatic(site);
  const session = await openBrowser();
  try {
    const { page } = session;
    await page.goto(`${server.url}?facing=0&row=0`, { waitUntil: 'load' });
    let count = (await waitReady(page, { responder: true })).recomputeCount;
    // in the page as source text: the bundler's helpers (tsx names functions) do not exist there
    await page.evaluate(`{
      const h = window.__burst;
      const seen = { computes: [], tasks: [], scripts: [] };
      window.__seen = seen;
      new PerformanceObserver((list) => {
        for (const e of list.getEntries()) seen.tasks.push({ at: e.startTime, ms: e.duration });
      }).observe({ type: 'longtask' });
      new PerformanceObserver((list) => {
        for (const e of list.getEntries()) {
          for (const x of e.scripts) seen.scripts.push({ at: x.startTime, ms: x.duration, what: \`\${x.invoker} \${x.sourceFunctionName || '(anonymous)'} \${x.sourceURL.split('/').pop()}:\${x.sourceCharPosition}\` });
        }
      }).observe({ type: 'long-animation-frame' });
      // A task every 5 ms (setTimeout) notes whether a computation is under way (started and not
      // yet shown): the ticks during each, the longest gap between ticks (the main thread busy) and
      // the computation's length. Animation frames separately: their longest gap (frame production,
      // which can wait on the software GPU with the main thread free).
      let started = h.counts.started, shown = h.recomputeCount, since = -1, ticks = 0, last = -1, gap = 0;
      let lastFrame = -1, frameGap = 0;
      const tick = () => {
        const now = performance.now();
        if (h.counts.started !== started) {
          started = h.counts.started;
          if (since < 0) [since, ticks, gap, frameGap] = [now, 0, 0, 0];
        } else if (since >= 0) {
          ticks++;
          gap = Math.max(gap, now - last);
        }
        last = now;
        if (h.recomputeCount !== shown) {
          shown = h.recomputeCount;
          if (since >= 0) seen.computes.push({ ticks, ms: now - since, maxGapMs: gap, maxFrameGapMs: frameGap });
          since = -1;
        }
        setTimeout(tick, 5);
      };
      setTimeout(tick, 5);
      const frame = (now) => {
        if (since >= 0 && lastFrame >= 0) frameGap = Math.max(frameGap, now - lastFrame);
        lastFrame = now;
        requestAnimationFrame(frame);
      };
      requestAnimationFrame(frame);
    }`);
    for (const facing of [40, 95, -150, 10, 135, -60, 170, -20, 80]) {
      await typeControl(page, 'facingDeg', facing);
      await waitForResult(page, count);
      count = (await hookState(page)).recomputeCount;
    }
    const seen = await page.evaluate(() => (window as unknown as { __seen: Seen }).__seen);
    const worst = [...seen.scripts].sort((a, b) => b.ms - a.ms).slice(0, 3);
    return {
      loadAverage: round(loadavg()[0]!),
      recomputes: seen.computes.length,
      computeMs: { p50: round(median(seen.computes.map((c) => c.ms))), max: round(Math.max(...seen.computes.map((c) => c.ms))) },
      // 5 ms timer ticks during each computation, and the longest the main thread kept them waiting
      ticksDuringCompute: { min: Math.min(...seen.computes.map((c) => c.ticks)), p50: median(seen.computes.map((c) => c.ticks)) },
      longestTickGapMs: { p50: round(median(seen.computes.map((c) => c.maxGapMs))), max: round(Math.max(...seen.computes.map((c) => c.maxGapMs))) },
      longestAnimationFrameGapMs: { p50: round(median(seen.computes.map((c) => c.maxFrameGapMs))), max: round(Math.max(...seen.computes.map((c) => c.maxFrameGapMs))) },
      // main-thread tasks over 50 ms during the nine recomputes, and the scripts inside frames over 50 ms
      longTasks: seen.tasks.length,
      longestTaskMs: round(Math.max(0, ...seen.tasks.map((t) => t.ms))),
      scriptsOver50Ms: seen.scripts.filter((s) => s.ms > 50).length,
      longestScripts: worst.map((s) => ({ ms: round(s.ms), what: s.what })),
    };
  } finally {
    await session.close();
    await server.close();
    rmSync(site, { recursive: true, force: true });
  }
}
