/**
 * The timeline bar, painted in the render worker: the recipient's segments (blue before, red
 * transition, green after), the transition band, the impact, labelled time ticks (with their unit)
 * and the playhead.
 * A cached background is repainted when the marks or the size change; DOM-free.
 */
import { cssColour as css, SEGMENT_COLOURS } from '../colours.ts';
import { makeCanvas, type AnyCanvas } from './canvas.ts';
import { timeLabel, timeStep, type TextBox } from './figure1-painter.ts';

export interface TimelineMarks {
  duration: number;
  fps: number;
  /** One segment label per display frame (SEGMENT values), or null before a result. */
  segment: Uint8Array | null;
  /** Scene time of the impact, seconds; negative when there is none. */
  impactTime: number;
  transition: { start: number; end: number } | null;
  /** Later hits (a one-two): each one's impact and transition, scene seconds. */
  later: { impactTime: number; transition: { start: number; end: number } }[];
}

type Ctx2D = CanvasRenderingContext2D | OffscreenCanvasRenderingContext2D;

export class TimelinePainter {
  private readonly ctx: Ctx2D;
  private readonly background: AnyCanvas = makeCanvas(1, 1);
  private marks: TimelineMarks = { duration: 0, fps: 30, segment: null, impactTime: -1, transition: null, later: [] };
  private width = 1;
  private height = 1;
  private painted = false;
  private drawnTime = NaN;
  /** The tick labels drawn with the current background, for the layout test. */
  labels: TextBox[] = [];
  labelsVersion = 0;

  constructor(private readonly canvas: AnyCanvas) {
    this.ctx = canvas.getContext('2d') as Ctx2D;
  }

  setSize(width: number, height: number): void {
    this.width = Math.max(1, Math.round(width));
    this.height = Math.max(1, Math.round(height));
    this.painted = false;
  }

  setMarks(marks: TimelineMarks): void {
    this.marks = marks;
    this.painted = false;
  }

  /** Paints the bar with the playhead at `time` (seconds); skips the work when nothing moved. */
  draw(time: number): void {
    const w = this.width, h = this.height;
    if (!this.painted) {
      this.canvas.width = w; this.canvas.height = h;
      this.background.width = w; this.background.height = h;
      this.paintBackground(this.background.getContext('2d') as Ctx2D, w, h);
      this.painted = true;
      this.drawnTime = NaN;
    }
    if (time === this.drawnTime) return;
    this.drawnTime = time;
    const ctx = this.ctx;
    ctx.clearRect(0, 0, w, h);
    ctx.drawImage(this.background, 0, 0);
    const d = this.marks.duration;
    if (d > 0) {
      const x = Math.round((time / d) * (w - 1)) + 0.5;
      ctx.strokeStyle = '#ffffff';
      ctx.lineWidth = 2;
      ctx.beginPath(); ctx.moveTo(x, 0); ctx.lineTo(x, h); ctx.stroke();
    }
  }

  private paintBackground(ctx: Ctx2D, w: number, h: number): void {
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
    const hits = m.impactTime >= 0 ? [{ impactTime: m.impactTime, transition: m.transition }, ...m.later] : [];
    for (const hit of hits) {
      if (!hit.transition) continue;
      ctx.fillStyle = 'rgba(224, 70, 60, 0.35)';
      ctx.fillRect(xOf(hit.transition.start), 0, xOf(hit.transition.end) - xOf(hit.transition.start), h * 0.55);
    }
    // labelled ticks, about 60 px apart, in the upper half
    this.labels = [];
    this.labelsVersion++;
    ctx.font = '9px system-ui, sans-serif';
    const step = timeStep(m.duration, w);
    for (let k = 0; k * step <= m.duration + 1e-6; k++) {
      const x = Math.round(xOf(k * step));
      ctx.fillStyle = '#8d96a5';
      ctx.fillRect(x, 0, 1, h * 0.3);
      if (k === 0) continue;
      const label = timeLabel(k * step), tw = ctx.measureText(label).width;
      const lx = Math.min(x + 2, w - tw - 1);
      ctx.fillStyle = '#c3cad5';
      ctx.fillText(label, lx, 9);
      this.labels.push({ text: label, x: lx, y: 1, w: tw, h: 9 });
    }
    ctx.fillStyle = '#ffd34d';
    for (const hit of hits) ctx.fillRect(Math.round(xOf(hit.impactTime)) - 1, 0, 3, h);
  }
}
