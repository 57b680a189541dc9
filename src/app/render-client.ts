/**
 * The page's handle on everything the renderer draws: the 3D view, the Figure 1 plot and the
 * timeline bar, three canvases in their hosts whose drawing is done by the render worker
 * (render/render.worker.ts) through OffscreenCanvas, or on the page itself when the browser cannot
 * transfer a canvas. Keeps the last scene messages so that a render worker that dies is replaced,
 * on fresh canvases, without losing the picture. Sizes follow the hosts (ResizeObserver).
 */
import type { FromRender, Sizes, ToRender } from './render/protocol.ts';

export interface RenderHosts {
  view: HTMLElement;
  plot: HTMLElement;
  timeline: HTMLElement;
  /** The Figure 2 strip. */
  strip: HTMLElement;
}

type Canvases = { view: HTMLCanvasElement; plot: HTMLCanvasElement; timeline: HTMLCanvasElement; strip: HTMLCanvasElement };

export class RenderClient {
  canvases!: Canvases;
  /** 'worker' or 'page': where the drawing is done. */
  mode: 'worker' | 'page' = 'worker';
  private worker: Worker | null = null;
  private local: { handle(m: ToRender): void } | null = null;
  private readonly replay = new Map<string, ToRender>();
  private readonly rowResults = new Map<number, ToRender>();
  private readonly sizes: Sizes = { view: { width: 1, height: 1 }, plot: { width: 1, height: 1 }, timeline: { width: 1, height: 1 }, strip: { width: 1, height: 1 } };
  /** Renderer messages: stats, clock, errors. */
  onMessage: (m: FromRender) => void = () => {};
  onRestart: (why: string) => void = () => {};
  /** Called with the new 3D canvas whenever one is made (to bind the pointer controls to it). */
  onCanvas: (c: HTMLCanvasElement) => void = () => {};
  /** Called when the view's size changes (CSS pixels). */
  onResize: (width: number, height: number) => void = () => {};
  private pictured!: () => void;
  /** Resolves when the view shows its first picture (its canvas is then on the page). */
  readonly firstPicture = new Promise<void>((resolve) => (this.pictured = resolve));

  constructor(private readonly hosts: RenderHosts) {}

  async start(): Promise<void> {
    this.measure();
    const canvases = this.makeCanvases();
    if (typeof canvases.view.transferControlToOffscreen === 'function' && typeof Worker === 'function') {
      this.startWorker(canvases);
    } else {
      this.mode = 'page';
      const { RenderScene } = await import('./render/render-scene.ts');
      const scene = new RenderScene((m) => this.receive(m));
      this.local = scene;
      const as = (c: HTMLCanvasElement) => c as unknown as OffscreenCanvas;
      scene.handle({ type: 'init', canvas: as(canvases.view), plot: as(canvases.plot), timeline: as(canvases.timeline), strip: as(canvases.strip), sizes: this.sizes, pixelRatio: this.pixelRatio() });
    }
    const observer = new ResizeObserver(() => {
      this.measure();
      this.post({ type: 'resize', sizes: this.sizes, pixelRatio: this.pixelRatio() });
      this.onResize(this.sizes.view.width, this.sizes.view.height);
    });
    for (const h of [this.hosts.view, this.hosts.plot, this.hosts.timeline, this.hosts.strip]) observer.observe(h);
  }

  get viewSize(): { width: number; height: number } {
    return this.sizes.view;
  }

  private measure(): void {
    for (const k of ['view', 'plot', 'timeline', 'strip'] as const) {
      this.sizes[k].width = Math.max(1, this.hosts[k].clientWidth);
      this.sizes[k].height = Math.max(1, this.hosts[k].clientHeight);
    }
  }

  /**
   * New canvases for the three surfaces. The 2D ones join their hosts at once; the 3D one joins
   * with its first picture (see receive), so the view never flashes blank.
   */
  private makeCanvases(): Canvases {
    const make = (): HTMLCanvasElement => {
      const c = document.createElement('canvas');
      c.style.width = '100%';
      c.style.height = '100%';
      c.style.display = 'block';
      return c;
    };
    if (this.canvases) for (const c of Object.values(this.canvases)) c.remove();
    const canvases = { view: make(), plot: make(), timeline: make(), strip: make() };
    canvases.plot.id = 'figure1';
    canvases.strip.id = 'figure2';
    this.hosts.plot.appendChild(canvases.plot);
    this.hosts.timeline.appendChild(canvases.timeline);
    this.hosts.strip.prepend(canvases.strip);
    this.canvases = canvases;
    this.onCanvas(canvases.view);
    return canvases;
  }

  private pixelRatio(): number {
    return Math.min(window.devicePixelRatio || 1, 1.5);
  }

  private startWorker(c: Canvases): void {
    const worker = new Worker(new URL('./render/render.worker.ts', import.meta.url), { type: 'module', name: 'burst-render' });
    this.worker = worker;
    worker.onmessage = (e: MessageEvent<FromRender>) => this.receive(e.data);
    worker.onerror = (e) => {
      e.preventDefault();
      this.restart(e.message || 'the render worker failed');
    };
    const view = c.view.transferControlToOffscreen();
    const plot = c.plot.transferControlToOffscreen();
    const timeline = c.timeline.transferControlToOffscreen();
    const strip = c.strip.transferControlToOffscreen();
    const init: ToRender = { type: 'init', canvas: view, plot, timeline, strip, sizes: this.sizes, pixelRatio: this.pixelRatio() };
    worker.postMessage(init, [view, plot, timeline, strip]);
  }

  /** Replaces a dead render worker with a new one on new canvases and replays the scene. */
  private restart(why: string): void {
    this.worker?.terminate();
    this.worker = null;
    this.onRestart(why);
    this.startWorker(this.makeCanvases());
    for (const m of this.replay.values()) this.send(m);
    for (const m of this.rowResults.values()) this.send(m);
  }

  private receive(m: FromRender): void {
    if (m.type === 'drawn' && !this.canvases.view.isConnected) {
      this.hosts.view.appendChild(this.canvases.view);
      this.pictured();
    }
    this.onMessage(m);
  }

  private send(m: ToRender): void {
    if (this.worker) this.worker.postMessage(m);
    else this.local?.handle(m);
  }

  post(m: ToRender): void {
    if (m.type === 'row-result') this.rowResults.set(m.facingDeg, m);
    else if (m.type === 'row-clear') this.rowResults.clear();
    else if (m.type === 'crash') { /* never replayed */ }
    else if (m.type === 'playback') {
      // settings survive a restart; one-off commands (toggle, seek, step) do not
      if (m.command.op === 'speed' || m.command.op === 'loop') this.replay.set(`playback-${m.command.op}`, m);
    }
    else this.replay.set(m.type, m);
    this.send(m);
  }
}
