/**
 * The paper's Figure 1 plot, live: the recipient's waist height (metres) over scene time (seconds),
 * coloured by segment (blue before the impact, red transition, green after), with simulation 1,
 * simulation 2 and the final blend of the transition, the impact and the playhead. Painted in the
 * render worker on a transferred 2D canvas, from a cached background; DOM-free.
 */
import { cssColour as css, SEGMENT_COLOURS } from '../colours.ts';
import { makeCanvas, type AnyCanvas } from './canvas.ts';

export interface PlotCurve {
  /** Scene times, seconds. */
  times: Float32Array;
  /** Waist heights, metres. */
  y: Float32Array;
}

export interface PlotData {
  duration: number;
  fps: number;
  /** Final waist height per display frame, metres. */
  waist: Float32Array;
  segment: Uint8Array | null;
  impactTime: number;
  transition: { start: number; end: number } | null;
  /** Later hits (a one-two): each one's impact and transition, scene seconds. */
  later: { impactTime: number; transition: { start: number; end: number } }[];
  sim1: PlotCurve | null;
  sim2: PlotCurve | null;
  blend: PlotCurve | null;
}

const STYLE = {
  sim1: { colour: '#f0a640', dash: [5, 4], label: 'simulation 1' },
  sim2: { colour: '#c77dff', dash: [2, 3], label: 'simulation 2' },
  blend: { colour: '#f4f4f4', dash: [] as number[], label: 'final blend' },
};

type Ctx2D = CanvasRenderingContext2D | OffscreenCanvasRenderingContext2D;

export class Figure1Painter {
  private readonly ctx: Ctx2D;
  private readonly background: AnyCanvas = makeCanvas(1, 1);
  private data: PlotData | null = null;
  private width = 1;
  private height = 1;
  private sized = '';
  private yMin = 0;
  private yMax = 1.2;
  private readonly pad = { l: 34, r: 8, t: 16, b: 18 };

  private drawnAt = NaN;

  constructor(private readonly canvas: AnyCanvas) {
    this.ctx = canvas.getContext('2d') as Ctx2D;
  }

  /** The canvas's size in pixels. */
  setSize(width: number, height: number): void {
    this.width = Math.max(1, Math.round(width));
    this.height = Math.max(1, Math.round(height));
  }

  setData(data: PlotData | null): void {
    this.data = data;
    if (data) {
      let lo = Infinity, hi = -Infinity;
      const scan = (a: Float32Array): void => {
        for (let i = 0; i < a.length; i++) { const v = a[i]!; if (v < lo) lo = v; if (v > hi) hi = v; }
      };
      scan(data.waist);
      for (const c of [data.sim1, data.sim2, data.blend]) if (c) scan(c.y);
      if (!Number.isFinite(lo)) { lo = 0; hi = 1.2; }
      const span = Math.max(0.2, hi - lo);
      this.yMin = Math.max(0, lo - 0.1 * span);
      this.yMax = hi + 0.1 * span;
    }
    this.sized = '';
  }

  /** Repaints; `time` is the playhead (scene seconds). */
  draw(time: number): void {
    const c = this.canvas;
    const w = this.width, h = this.height;
    const key = `${w}x${h}`;
    if (key !== this.sized) {
      c.width = w; c.height = h;
      this.background.width = w; this.background.height = h;
      this.paint(this.background.getContext('2d') as Ctx2D, w, h);
      this.sized = key;
    } else if (time === this.drawnAt) {
      return;
    }
    this.drawnAt = time;
    const ctx = this.ctx;
    ctx.clearRect(0, 0, w, h);
    ctx.drawImage(this.background, 0, 0);
    const d = this.data;
    if (d && d.duration > 0) {
      const x = this.x(time, w);
      ctx.strokeStyle = 'rgba(255,255,255,0.7)';
      ctx.lineWidth = 1;
      ctx.setLineDash([]);
      ctx.beginPath(); ctx.moveTo(x, this.pad.t); ctx.lineTo(x, h - this.pad.b); ctx.stroke();
    }
  }

  private x(t: number, w: number): number {
    const d = this.data;
    const span = d && d.duration > 0 ? d.duration : 1;
    return this.pad.l + (t / span) * (w - this.pad.l - this.pad.r);
  }

  private y(v: number, h: number): number {
    return h - this.pad.b - ((v - this.yMin) / (this.yMax - this.yMin)) * (h - this.pad.t - this.pad.b);
  }

  private paint(ctx: Ctx2D, w: number, h: number): void {
    const p = this.pad;
    ctx.fillStyle = '#1f2228';
    ctx.fillRect(0, 0, w, h);
    ctx.font = '10px system-ui, sans-serif';
    ctx.fillStyle = '#9aa3b2';
    ctx.fillText('waist height (m) over time (s)', p.l, 11);
    const d = this.data;
    // axes and ticks
    ctx.strokeStyle = '#4a505c';
    ctx.lineWidth = 1;
    ctx.beginPath(); ctx.moveTo(p.l, p.t); ctx.lineTo(p.l, h - p.b); ctx.lineTo(w - p.r, h - p.b); ctx.stroke();
    const yStep = this.yMax - this.yMin > 0.8 ? 0.2 : 0.1;
    for (let v = Math.ceil(this.yMin / yStep) * yStep; v <= this.yMax; v += yStep) {
      const y = this.y(v, h);
      ctx.fillStyle = '#7c8594';
      ctx.fillText(v.toFixed(1), 4, y + 3);
      ctx.fillStyle = '#2c3038';
      ctx.fillRect(p.l + 1, Math.round(y), w - p.l - p.r - 1, 1);
    }
    if (!d || d.duration <= 0) return;
    ctx.fillStyle = '#7c8594';
    for (let s = 0; s <= d.duration + 1e-6; s += 1) ctx.fillText(String(s), this.x(s, w) - 3, h - 5);
    const hits = d.impactTime >= 0 ? [{ impactTime: d.impactTime, transition: d.transition }, ...d.later] : [];
    for (const hit of hits) {
      if (hit.transition) {
        ctx.fillStyle = 'rgba(224, 70, 60, 0.16)';
        const a = this.x(hit.transition.start, w), b = this.x(hit.transition.end, w);
        ctx.fillRect(a, p.t, b - a, h - p.t - p.b);
      }
      ctx.fillStyle = '#ffd34d';
      ctx.fillRect(Math.round(this.x(hit.impactTime, w)), p.t, 1, h - p.t - p.b);
    }
    // the final motion, one colour per segment
    ctx.lineWidth = 2.5;
    ctx.setLineDash([]);
    const n = d.waist.length;
    for (let i = 1; i < n; i++) {
      const s = d.segment ? d.segment[i]! : 0;
      ctx.strokeStyle = css(SEGMENT_COLOURS[s] ?? 0x888888);
      ctx.beginPath();
      ctx.moveTo(this.x((i - 1) / d.fps, w), this.y(d.waist[i - 1]!, h));
      ctx.lineTo(this.x(i / d.fps, w), this.y(d.waist[i]!, h));
      ctx.stroke();
    }
    // the intermediate trajectories
    let legendX = w - p.r - 4;
    // the segment colours, then the trajectories, right-aligned along the top
    for (const [label, colour] of [['after', SEGMENT_COLOURS[2]!], ['transition', SEGMENT_COLOURS[1]!], ['before', SEGMENT_COLOURS[0]!]] as const) {
      const tw = ctx.measureText(label).width;
      legendX -= tw;
      ctx.fillStyle = css(colour);
      ctx.fillText(label, legendX, 11);
      legendX -= 10;
    }
    for (const name of ['blend', 'sim2', 'sim1'] as const) {
      const curve = d[name];
      const st = STYLE[name];
      if (!curve || curve.times.length < 2) continue;
      ctx.strokeStyle = st.colour;
      ctx.lineWidth = name === 'blend' ? 1.2 : 1.5;
      ctx.setLineDash(st.dash);
      ctx.beginPath();
      const n = Math.min(curve.times.length, curve.y.length);
      for (let i = 0; i < n; i++) {
        const x = this.x(curve.times[i]!, w), y = this.y(curve.y[i]!, h);
        if (i === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y);
      }
      ctx.stroke();
      ctx.setLineDash([]);
      const tw = ctx.measureText(st.label).width;
      legendX -= tw;
      ctx.fillStyle = st.colour;
      ctx.fillText(st.label, legendX, 11);
      legendX -= 12;
    }
  }
}
