/**
 * The timeline row on the page: play/pause, step back and forward one frame, the speed (1x is real
 * time; slow motion only when asked), the readout of playback time and render rate, and the bar
 * (painted by the render worker, see render/timeline-painter.ts) that the pointer scrubs.
 * The page holds no clock: every action is a playback command to the renderer, which reports the
 * time back (setClock).
 */
import type { PlaybackCommand } from './render/protocol.ts';

/** Inline SVG icons (no icon font needed). */
const svg = (path: string): string => `<svg width="12" height="12" viewBox="0 0 12 12" aria-hidden="true"><path fill="currentColor" d="${path}"/></svg>`;
const ICONS: Record<string, string> = {
  play: svg('M2 1l9 5-9 5z'),
  pause: svg('M2 1h3v10H2zM7 1h3v10H7z'),
  back: svg('M1 1h2v10H1zM11 1v10L4 6z'),
  forward: svg('M9 1h2v10H9zM1 1v10l7-5z'),
};

/** The speeds offered, multiples of real time. */
export const SPEEDS: readonly number[] = [1, 0.5, 0.25, 0.1];

/** "1x", "0.25x": a speed as the page labels it. */
export function speedLabel(v: number): string {
  return `${Number(v.toFixed(2))}x`;
}

export class Timeline {
  readonly element = document.createElement('div');
  /** Holds the bar's canvas (which the render client makes); scrubbing listens here. */
  readonly barHost = document.createElement('div');
  private readonly playButton: HTMLButtonElement;
  private readonly readout = document.createElement('span');
  private readonly fpsReadout = document.createElement('span');
  readonly speedSelect = document.createElement('select');
  private duration = 0;
  private shownText = '';
  /** The user picked a speed (a multiple of real time). */
  onSpeed: (speed: number) => void = () => {};

  constructor(command: (c: PlaybackCommand) => void) {
    const el = this.element;
    el.id = 'timeline';
    const button = (icon: string, title: string, action: string, c: PlaybackCommand): HTMLButtonElement => {
      const b = document.createElement('button');
      b.type = 'button';
      b.innerHTML = ICONS[icon]!;
      b.title = title;
      b.setAttribute('aria-label', title);
      b.dataset.action = action;
      b.addEventListener('click', () => command(c));
      el.appendChild(b);
      return b;
    };
    button('back', 'step back one frame (\u2190)', 'step-back', { op: 'step', value: -1 });
    this.playButton = button('pause', 'play / pause (space)', 'play', { op: 'toggle' });
    button('forward', 'step forward one frame (\u2192)', 'step-forward', { op: 'step', value: 1 });
    this.speedSelect.dataset.control = 'speed-select';
    this.speedSelect.title = 'playback speed: 1x is real time, below 1x slow motion';
    this.speedSelect.setAttribute('aria-label', 'playback speed');
    this.setSpeed(1);
    this.speedSelect.addEventListener('change', () => this.onSpeed(Number(this.speedSelect.value)));
    this.readout.className = 'readout';
    this.readout.title = 'playback time / length of the response, seconds';
    this.fpsReadout.className = 'fps';
    this.fpsReadout.title = 'frames the 3D view draws per second (the motion plays in real time whatever this is)';
    this.barHost.className = 'bar';
    this.barHost.title = 'scrub: drag; the yellow line marks the impact, the red band the transition';
    el.append(this.speedSelect, this.readout, this.barHost, this.fpsReadout);

    let dragging = false;
    const scrub = (e: PointerEvent): void => {
      const r = this.barHost.getBoundingClientRect();
      const u = Math.min(Math.max((e.clientX - r.left) / Math.max(1, r.width), 0), 1);
      command({ op: 'seek', value: u * this.duration, pause: true });
    };
    this.barHost.addEventListener('pointerdown', (e) => {
      dragging = true;
      this.barHost.setPointerCapture(e.pointerId);
      scrub(e);
    });
    this.barHost.addEventListener('pointermove', (e) => dragging && scrub(e));
    this.barHost.addEventListener('pointerup', () => (dragging = false));
    window.addEventListener('keydown', (e) => {
      if ((e.target as HTMLElement | null)?.closest?.('input, select, textarea')) return;
      if (e.code === 'Space') { command({ op: 'toggle' }); e.preventDefault(); }
      else if (e.code === 'ArrowRight') command({ op: 'step', value: 1 });
      else if (e.code === 'ArrowLeft') command({ op: 'step', value: -1 });
    });
  }

  /** Shows `speed` as the selected one (adding it when a link asked for another). */
  setSpeed(speed: number): void {
    const values = SPEEDS.includes(speed) ? SPEEDS : [...SPEEDS, speed].sort((a, b) => b - a);
    if (this.speedSelect.options.length !== values.length) {
      this.speedSelect.replaceChildren(...values.map((v) => {
        const o = document.createElement('option');
        o.value = String(v);
        o.textContent = v === 1 ? '1x real time' : `${speedLabel(v)} slow`;
        return o;
      }));
    }
    this.speedSelect.value = String(speed);
  }

  /** Shows the renderer's clock: scene time and the result's length (s), and the 3D view's frames per second. */
  setClock(time: number, duration: number, playing: boolean, renderFps: number): void {
    this.duration = duration;
    const icon = playing ? 'pause' : 'play';
    if (this.playButton.dataset.icon !== icon) {
      this.playButton.dataset.icon = icon;
      this.playButton.innerHTML = ICONS[icon]!;
    }
    const text = `${time.toFixed(2)} / ${duration.toFixed(2)} s`;
    if (text !== this.shownText) this.readout.textContent = this.shownText = text;
    // a paused view that does not change draws nothing: say so rather than a rate near 0
    this.fpsReadout.textContent = playing ? `${renderFps.toFixed(0)} fps` : 'paused';
  }
}
