/**
 * The page's handle on the 3D view: a canvas in the viewport whose drawing is done by the render
 * worker (render/render.worker.ts) through an OffscreenCanvas, or on the page itself when the
 * browser cannot transfer a canvas. Keeps the last scene messages so that a render worker that
 * dies is replaced, on a fresh canvas, without losing the picture.
 */
import type { FromRender, ToRender } from './render/protocol.ts';

export class RenderClient {
  canvas!: HTMLCanvasElement;
  /** 'worker' or 'page': where the scene is drawn. */
  mode: 'worker' | 'page' = 'worker';
  private worker: Worker | null = null;
  private local: { handle(m: ToRender): void } | null = null;
  private readonly replay = new Map<string, ToRender>();
  private rowResults = new Map<number, ToRender>();
  /** Renderer stats, errors and restarts. */
  onMessage: (m: FromRender) => void = () => {};
  onRestart: (why: string) => void = () => {};
  /** Called with the new canvas whenever one is made (to re-bind pointer controls). */
  onCanvas: (c: HTMLCanvasElement) => void = () => {};

  constructor(private readonly host: HTMLElement) {}

  async start(): Promise<void> {
    const canvas = this.makeCanvas();
    if (typeof canvas.transferControlToOffscreen === 'function' && typeof Worker === 'function') {
      this.startWorker(canvas);
    } else {
      this.mode = 'page';
      const { RenderScene } = await import('./render/render-scene.ts');
      const scene = new RenderScene((m) => this.onMessage(m));
      this.local = scene;
      const { width, height } = this.size();
      scene.handle({ type: 'init', canvas: canvas as unknown as OffscreenCanvas, width, height, pixelRatio: this.pixelRatio() });
    }
  }

  private makeCanvas(): HTMLCanvasElement {
    this.canvas?.remove();
    const c = document.createElement('canvas');
    c.style.width = '100%';
    c.style.height = '100%';
    c.style.display = 'block';
    this.host.appendChild(c);
    this.canvas = c;
    this.onCanvas(c);
    return c;
  }

  private size(): { width: number; height: number } {
    return { width: Math.max(1, this.host.clientWidth), height: Math.max(1, this.host.clientHeight) };
  }

  private pixelRatio(): number {
    return Math.min(window.devicePixelRatio || 1, 1.5);
  }

  private startWorker(canvas: HTMLCanvasElement): void {
    const worker = new Worker(new URL('./render/render.worker.ts', import.meta.url), { type: 'module', name: 'burst-render' });
    this.worker = worker;
    worker.onmessage = (e: MessageEvent<FromRender>) => this.onMessage(e.data);
    worker.onerror = (e) => {
      e.preventDefault();
      this.restart(e.message || 'the render worker failed');
    };
    const offscreen = canvas.transferControlToOffscreen();
    const { width, height } = this.size();
    worker.postMessage({ type: 'init', canvas: offscreen, width, height, pixelRatio: this.pixelRatio() } satisfies ToRender, [offscreen]);
  }

  /** Replaces a dead render worker with a new one on a new canvas and replays the scene. */
  private restart(why: string): void {
    this.worker?.terminate();
    this.worker = null;
    this.onRestart(why);
    this.startWorker(this.makeCanvas());
    for (const m of this.replay.values()) this.send(m);
    for (const m of this.rowResults.values()) this.send(m);
  }

  private send(m: ToRender): void {
    if (this.worker) this.worker.postMessage(m);
    else this.local?.handle(m);
  }

  post(m: ToRender): void {
    if (m.type === 'row-result') this.rowResults.set(m.facingDeg, m);
    else if (m.type === 'row-clear') this.rowResults.clear();
    else if (m.type !== 'frame') this.replay.set(m.type, m);
    this.send(m);
  }

  /** Tells the renderer the viewport's current size. */
  resize(): { width: number; height: number } {
    const s = this.size();
    this.post({ type: 'resize', width: s.width, height: s.height, pixelRatio: this.pixelRatio() });
    return s;
  }
}
