/**
 * The paper's Figure 1 plot, live: the recipient's waist height (metres) over scene time (seconds),
 * coloured by segment (blue before the impact, red transition, green after), with simulation 1,
 * simulation 2 and the final blend of the transition, the impact and the playhead. Painted in the
 * render worker on a transferred 2D canvas, from a cached background; DOM-free.
 */
import { cssColour as css, SEGMENT_COLOURS, SIM1_COLOUR, SIM2_COLOUR } from '../colours.ts';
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
  sim1: { colour: css(SIM1_COLOUR), dash: [5, 4], label: 'simulation 1' },
  sim2: { colour: css(SIM2_COLOUR), dash: [2, 3], label: 'simulation 2' },
  // cyan, not white: a thin white line over the red transition reads as pink
  blend: { colour: '#5fd7e8', dash: [] as number[], label: 'final blend' },
};

/** A piece of text the painter drew: its words and its box, canvas pixels. */
export interface TextBox {
  text: string;
  x: number;
  y: number;
  w: number;
  h: number;
}

/** Tick spacing (seconds) for a time axis `duration` seconds long drawn `pixels` wide: about 60 px apart. */
export function timeStep(duration: number, pixels: number): number {
  for (const s of [0.1, 0.25, 0.5, 1, 2, 5]) if ((pixels * s) / Math.max(duration, 1e-6) >= 60) return s;
  return 10;
}

/** "0.5 s": a tick label. */
export function timeLabel(t: number): string {
  return `${Number(t.toFixed(2))} s`;
}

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
  /** The text drawn with the current background (title, legend, tick labels), for the layout test. */
  labels: TextBox[] = [];
  /** Bumped each time the labels change. */
  labelsVersion = 0;

  private drawnAt = NaN;

  constructor(private readonly canvas: AnyCanvas) {
    this.ctx = canvas.getContext('2d') as Ctx2D;
  }

  get size(): [number, number] {
    return [this.width, this.height];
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
      // the playhead: brighter and wider than any mark, with a head, so it never reads as the transition's edge
      const x = Math.round(this.x(time, w)) + 0.5;
      ctx.strokeStyle = '#ffffff';
      ctx.lineWidth = 2;
      ctx.setLineDash([]);
      ctx.beginPath(); ctx.moveTo(x, this.pad.t); ctx.lineTo(x, h - this.pad.b); ctx.stroke();
      ctx.fillStyle = '#ffffff';
      ctx.beginPath(); ctx.moveTo(x - 4, this.pad.t - 1); ctx.lineTo(x + 4, this.pad.t - 1); ctx.lineTo(x, this.pad.t + 5); ctx.fill();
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
    const d = this.data;
    // the title at the left, the legend right-aligned after it: on the same line when both fit, else below
    const title = 'waist height (m) over time (s)';
    const legend: { text: string; colour: string }[] = [
      { text: 'before', colour: css(SEGMENT_COLOURS[0]!) },
      { text: 'transition', colour: css(SEGMENT_COLOURS[1]!) },
      { text: 'after', colour: css(SEGMENT_COLOURS[2]!) },
    ];
    if (d) for (const name of ['sim1', 'sim2', 'blend'] as const) if (d[name] && d[name]!.times.length >= 2) legend.push({ text: STYLE[name].label, colour: STYLE[name].colour });
    const gapPx = 10;
    const titleW = ctx.measureText(title).width;
    const legendW = legend.reduce((sum, l) => sum + ctx.measureText(l.text).width + gapPx, -gapPx);
    const oneLine = p.l + titleW + 16 + legendW <= w - p.r - 4;
    p.t = oneLine ? 16 : 28;
    this.labels = [];
    const text = (t: string, x: number, y: number, colour: string): void => {
      ctx.fillStyle = colour;
      ctx.fillText(t, x, y);
      this.labels.push({ text: t, x, y: y - 9, w: ctx.measureText(t).width, h: 11 });
    };
    text(title, p.l, 11, '#9aa3b2');
    {
      const y = oneLine ? 11 : 23;
      let x = oneLine ? w - p.r - 4 - legendW : Math.max(p.l, w - p.r - 4 - legendW);
      for (const l of legend) {
        text(l.text, x, y, l.colour);
        x += ctx.measureText(l.text).width + gapPx;
      }
    }
    // axes and ticks
    ctx.strokeStyle = '#4a505c';
    ctx.lineWidth = 1;
    ctx.beginPath(); ctx.moveTo(p.l, p.t); ctx.lineTo(p.l, h - p.b); ctx.lineTo(w - p.r, h - p.b); ctx.stroke();
    const yStep = this.yMax - this.yMin > 0.8 ? 0.2 : 0.1;
    for (let v = Math.ceil(this.yMin / yStep) * yStep; v <= this.yMax; v += yStep) {
      const y = this.y(v, h);
      if (y < p.t + 4) continue; // under the legend
      text(v.toFixed(1), 4, y + 3, '#7c8594');
      ctx.fillStyle = '#2c3038';
      ctx.fillRect(p.l + 1, Math.round(y), w - p.l - p.r - 1, 1);
    }
    this.labelsVersion++;
    if (!d || d.duration <= 0) return;
    // time ticks with their unit, about 60 px apart
    const step = timeStep(d.duration, w - p.l - p.r);
    for (let k = 0; k * step <= d.duration + 1e-6; k++) {
      const t = k * step, label = timeLabel(t), x = this.x(t, w);
      const tw = ctx.measureText(label).width;
      ctx.fillStyle = '#3a3f49';
      ctx.fillRect(Math.round(x), h - p.b, 1, 3);
      text(label, Math.min(Math.max(x - tw / 2, p.l - 4), w - tw - 1), h - 5, '#7c8594');
    }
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
    }
  }
}
