/**
 * Helpers for the demo page's browser tests: wait for the page's test hook (window.__burst, see
 * src/app/hook.ts), drive controls through the real lil-gui widgets, and read the 3D view's pixels.
 */
import type { Page } from 'playwright-core';
import type { BurstHook, ResultSummary } from '../../src/app/hook.ts';

type HookView = Omit<BurstHook, 'setControl' | 'seek' | 'play' | 'pause' | 'pickCandidate' | 'exportJson' | 'exportBvh' | 'viewCheck' | 'lookAt' | 'bodyPose' | 'screenOf'>;

/** A JSON copy of the hook's figures. */
export async function hookState(page: Page): Promise<HookView> {
  return page.evaluate(() => {
    const h = window.__burst;
    if (!h) throw new Error('e2e: the page has no window.__burst test hook');
    return JSON.parse(JSON.stringify(h)) as HookView;
  });
}

/** Waits until the page is ready; `responder: true` also requires a working responder and a first result. */
export async function waitReady(page: Page, opts: { responder?: boolean; timeout?: number } = {}): Promise<HookView> {
  const timeout = opts.timeout ?? 90_000;
  await page.waitForFunction(() => window.__burst?.ready === true, null, { timeout });
  if (opts.responder) {
    await page.waitForFunction(() => window.__burst?.responder !== 'starting', null, { timeout });
    const s = await hookState(page);
    // Fail loudly, not skip: the page must have a responder.
    if (s.responder !== 'ready') {
      throw new Error(`e2e: the page's responder is "${s.responder}", expected "ready"; errors: ${JSON.stringify(s.errors)}`);
    }
    await page.waitForFunction(() => (window.__burst?.recomputeCount ?? 0) >= 1 && !window.__burst?.busy, null, { timeout });
    // and the camera has finished gliding to the result's framing
    await page.waitForFunction(() => window.__burst?.camera.settling === false, null, { timeout });
  }
  return hookState(page);
}

/** Waits for more than `count` results shown and no work pending in the main lane; returns the last summary. */
export async function waitForResult(page: Page, count: number, timeout = 90_000): Promise<ResultSummary> {
  await page.waitForFunction(
    (n) => {
      const h = window.__burst;
      return !!h && h.recomputeCount > n && !h.busy;
    },
    count,
    { timeout },
  );
  const s = await hookState(page);
  if (!s.lastResult) throw new Error('e2e: a result was counted but lastResult is null');
  return s.lastResult;
}

/**
 * Sets a numeric control the way a user does: types into its lil-gui number field and presses
 * Enter (the page finds the field by data-control).
 */
export async function typeControl(page: Page, name: string, value: number): Promise<void> {
  const input = page.locator(`[data-control="${name}"] input`).first();
  await input.click({ clickCount: 3 });
  await input.fill(String(value));
  await input.press('Enter');
}

/**
 * Drags a numeric control's lil-gui slider with the mouse from where it is to `fraction` of its
 * width (0 = its minimum, 1 = its maximum), in a few steps, as a user does.
 */
export async function dragSlider(page: Page, name: string, fraction: number): Promise<void> {
  const slider = page.locator(`[data-control="${name}"] .lil-slider`).first();
  const box = await slider.boundingBox();
  if (!box) throw new Error(`e2e: the slider of "${name}" is not visible`);
  const y = box.y + box.height / 2;
  const fill = await slider.evaluate((el) => {
    const f = el.querySelector('.lil-fill') as HTMLElement | null;
    return f ? f.getBoundingClientRect().width / Math.max(1, el.getBoundingClientRect().width) : 0.5;
  });
  await page.mouse.move(box.x + fill * box.width, y);
  await page.mouse.down();
  for (let k = 1; k <= 6; k++) {
    const u = fill + ((fraction - fill) * k) / 6;
    await page.mouse.move(box.x + u * box.width, y);
    await page.waitForTimeout(30);
  }
  await page.mouse.up();
}

/**
 * Pauses playback at scene time t (seconds) and waits until the renderer has drawn a frame of that
 * moment after this call (so the picture reflects every message sent before it).
 */
export async function holdAt(page: Page, t: number): Promise<void> {
  // the camera glides to each new result's framing: let it arrive first
  await page.waitForFunction(() => window.__burst?.camera.settling === false, null, { timeout: 30_000 });
  const sent = await page.evaluate((time) => {
    window.__burst!.pause();
    window.__burst!.seek(time);
    return window.__burst!.playback.sent;
  }, t);
  // a 3D frame drawn after both commands arrived (and so after every message sent before them)
  await page.waitForFunction(
    ({ time, sent }) => {
      const p = window.__burst!.playback;
      return p.drawnCommands >= sent && !p.playing && Math.abs(p.drawnTime - Math.min(time, p.duration)) < 1e-6;
    },
    { time: t, sent },
    { timeout: 30_000 },
  );
  // and the picture has reached the canvas
  await page.waitForTimeout(400);
}

/** The 3D view's pixels, downscaled to 160 px wide, as RGB bytes. */
export async function viewPixels(page: Page): Promise<number[]> {
  return page.evaluate(() => {
    const src = document.querySelector('#viewport canvas') as HTMLCanvasElement | null;
    if (!src) throw new Error('no canvas in #viewport');
    const w = 160, h = Math.max(1, Math.round((src.clientHeight / Math.max(1, src.clientWidth)) * w));
    const c = document.createElement('canvas');
    c.width = w; c.height = h;
    const ctx = c.getContext('2d')!;
    ctx.drawImage(src, 0, 0, w, h);
    const d = ctx.getImageData(0, 0, w, h).data;
    const out: number[] = [];
    for (let i = 0; i < d.length; i += 4) out.push(d[i]!, d[i + 1]!, d[i + 2]!);
    return out;
  });
}

/** Fraction of pixels whose colour differs by more than 24 (sum over channels) between two pictures. */
export function pixelChange(a: number[], b: number[]): number {
  if (a.length !== b.length) return 1;
  let changed = 0;
  for (let i = 0; i < a.length; i += 3) {
    const d = Math.abs(a[i]! - b[i]!) + Math.abs(a[i + 1]! - b[i + 1]!) + Math.abs(a[i + 2]! - b[i + 2]!);
    if (d > 24) changed++;
  }
  return changed / (a.length / 3);
}

/** Mulberry32: a small seeded generator for test fixtures. */
export function seeded(seed: number): () => number {
  let s = seed >>> 0;
  return () => {
    s = (s + 0x6d2b79f5) >>> 0;
    let t = s;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** Dispatches a drop of files (name, text) on the page, as a file manager would. */
export async function dropFiles(page: Page, files: { name: string; text: string }[]): Promise<void> {
  await page.evaluate((list) => {
    const dt = new DataTransfer();
    for (const f of list) dt.items.add(new File([f.text], f.name, { type: 'application/octet-stream' }));
    const target = document.querySelector('#viewport') ?? document.body;
    for (const type of ['dragenter', 'dragover', 'drop']) {
      target.dispatchEvent(new DragEvent(type, { dataTransfer: dt, bubbles: true, cancelable: true }));
    }
  }, files);
}

/**
 * The page's query for the hard-hit preset's scenario (a spin kick at 2.5x strength on a walker
 * showing its left side, the Figure 2 strip off): a response that travels, for the framing and
 * camera tests (see KNOCKDOWN_QUERY for a fall).
 */
export const HARD_HIT_QUERY = 'attacker=humanoid3d_spinkick&recipient=humanoid3d_walk&strength=2.5&facing=90&row=0';

/**
 * The page's query for the knockdown preset's scenario (a kick at 2.5x strength in a standing
 * walker's front-left, the Figure 2 strip off): the recipient falls flat and goes on in the
 * shipped crawl, for the layout tests' pictures.
 */
export const KNOCKDOWN_QUERY = 'attacker=humanoid3d_kick&recipient=humanoid3d_walk&strength=2.5&facing=45&hold=1&row=0';
