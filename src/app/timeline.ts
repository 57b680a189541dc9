/**
 * The timeline row: play/pause, step back and forward one frame, the time readout, and a scrubbable
 * bar that shows the recipient's segments (blue before, red transition, green after), the impact
 * and the transition. Drawn on a 2D canvas; the playhead is redrawn each frame from a cached
 * background.
 */
import { cssColour as css, SEGMENT_COLOURS } from './colours.ts';
import type { Playback } from './playback.ts';

/** Inline SVG icons (no icon font needed). */
const svg = (path: string): string => `<svg width="12" height="12" viewBox="0 0 12 12" aria-hidden="true"><path fill="currentColor" d="${path}"/></svg>`;
const ICONS: Record<string, string> = {
  play: svg('M2 1l9 5-9 5z'),
  pause: svg('M2 1h3v10H2zM7 1h3v10H7z'),
  back: svg('M1 1h2v10H1zM11 1v10L4 6z'),
  forward: svg('M9 1h2v10H9zM1 1v10l7-5z'),
};

export interface TimelineMarks {
  duration: number;
  fps: number;
  /** One segment label per display frame (SEGMENT values), or null before a result. */
  segment: Uint8Array | null;
  /** Scene time of the impact, seconds; negative when there is none. */
  impactTime: number;
  transition: { start: number; end: number } | null;
}

export class Timeline {
  readonly element: HTMLElement;
  private readonly canvas: HTMLCanvasElement;
  private readonly ctx: CanvasRenderingContext2D;
  private readonly background = document.createElement('canvas');
  private readonly playButton: HTMLButtonElement;
  private readonly readout: HTMLElement;
  private marks: TimelineMarks = { duration: 0, fps: 30, segment: null, impactTime: -1, transition: null };
  private lastDrawn = '';

  constructor(private readonly playback: Playback) {
    const el = document.createElement('div');
    el.id = 'timeline';
    const button = (icon: string, title: string, action: () => void): HTMLButtonElement => {
      const b = document.createElement('button');
      b.type = 'button';
      b.innerHTML = ICONS[icon]!;
      b.setAttribute('aria-label', title);
      b.title = title;
      b.addEventListener('click', action);
      el.appendChild(b);
      return b;
    };
    button('back', 'step back one frame', () => playback.step(-1)).dataset.action = 'step-back';
    this.playButton = button('pause', 'play / pause (space)', () => playback.toggle());
    this.playButton.dataset.action = 'play';
    button('forward', 'step forward one frame', () => playback.step(1)).dataset.action = 'step-forward';
    this.readout = document.createElement('span');
    this.readout.className = 'readout';
    el.appendChild(this.readout);
    this.canvas = document.createElement('canvas');
    this.canvas.title = 'scrub: drag; the line marks the impact, the red band the transition';
    el.appendChild(this.canvas);
    this.ctx = this.canvas.getContext('2d')!;
    this.element = el;

    let dragging = false;
    const scrub = (e: PointerEvent): void => {
      const r = this.canvas.getBoundingClientRect();
      const u = Math.min(Math.max((e.clientX - r.left) / Math.max(1, r.width), 0), 1);
      playback.playing = false;
      playback.seek(u * playback.duration);
    };
    this.canvas.addEventListener('pointerdown', (e) => {
      dragging = true;
      this.canvas.setPointerCapture(e.pointerId);
      scrub(e);
    });
    this.canvas.addEventListener('pointermove', (e) => dragging && scrub(e));
    this.canvas.addEventListener('pointerup', () => (dragging = false));
    window.addEventListener('keydown', (e) => {
      if ((e.target as HTMLElement | null)?.closest?.('input, select, textarea')) return;
      if (e.code === 'Space') { playback.toggle(); e.preventDefault(); }
      else if (e.code === 'ArrowRight') playback.step(1);
      else if (e.code === 'ArrowLeft') playback.step(-1);
    });
  }

  setMarks(marks: TimelineMarks): void {
    this.marks = marks;
    this.lastDrawn = '';
  }

  /** Redraws the bar if its size or marks changed, then the playhead. */
  draw(): void {
    const c = this.canvas;
    const w = Math.max(1, c.clientWidth), h = Math.max(1, c.clientHeight);
    const key = `${w}x${h}`;
    if (key !== this.lastDrawn) {
      c.width = w; c.height = h;
      this.background.width = w; this.background.height = h;
      this.paintBackground(w, h);
      this.lastDrawn = key;
    }
    const ctx = this.ctx;
    ctx.clearRect(0, 0, w, h);
    ctx.drawImage(this.background, 0, 0);
    const p = this.playback;
    if (p.duration > 0) {
      const x = Math.round((p.time / p.duration) * (w - 1)) + 0.5;
      ctx.strokeStyle = '#ffffff';
      ctx.lineWidth = 2;
      ctx.beginPath(); ctx.moveTo(x, 0); ctx.lineTo(x, h); ctx.stroke();
    }
    const icon = p.playing ? 'pause' : 'play';
    if (this.playButton.dataset.icon !== icon) {
      this.playButton.dataset.icon = icon;
      this.playButton.innerHTML = ICONS[icon]!;
    }
    const frame = Math.round(p.time * p.fps);
    this.readout.textContent = `${p.time.toFixed(2)} s  frame ${frame}`;
  }

  private paintBackground(w: number, h: number): void {
    const ctx = this.background.getContext('2d')!;
    const m = this.marks;
    ctx.fillStyle = '#2c3038';
    ctx.fillRect(0, 0, w, h);
    if (m.duration <= 0) return;
    const xOf = (t: number): number => (t / m.duration) * w;
    // the segment strip along the lower half
    if (m.segment && m.segment.length > 0) {
      const n = m.segment.length;
      let start = 0;
      for (let i = 1; i <= n; i++) {
        if (i === n || m.segment[i] !== m.segment[start]) {
          ctx.fillStyle = css(SEGMENT_COLOURS[m.segment[start]!] ?? 0x888888);
          ctx.fillRect(xOf(start / m.fps), h * 0.55, xOf(i / m.fps) - xOf(start / m.fps) + 1, h * 0.45);
          start = i;
        }
      }
    }
    if (m.transition) {
      ctx.fillStyle = 'rgba(224, 70, 60, 0.35)';
      ctx.fillRect(xOf(m.transition.start), 0, xOf(m.transition.end) - xOf(m.transition.start), h * 0.55);
    }
    // one tick a second
    ctx.fillStyle = '#6d7584';
    for (let s = 0; s <= m.duration; s += 1) ctx.fillRect(Math.round(xOf(s)), 0, 1, h * 0.25);
    if (m.impactTime >= 0) {
      ctx.fillStyle = '#ffd34d';
      ctx.fillRect(Math.round(xOf(m.impactTime)) - 1, 0, 3, h);
    }
  }
}
