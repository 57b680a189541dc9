/**
 * Everything that moves on the page, driven by ToRender messages and run off the main thread: the
 * playback clock, the 3D view (the recipient coloured by segment, the attacker, the ghost of a
 * picked candidate, the ghosts of simulations 1 and 2, the Figure 2 row), the timeline bar and the
 * Figure 1 plot. DOM-free: it runs in the render worker, or on the page when OffscreenCanvas is
 * missing. Allocates nothing per frame.
 *
 * Pacing: a renderer slower than the display (a software rasteriser, a weak GPU) would otherwise
 * take every core it can get; the 3D view then rests for half its frame cost between frames, while
 * the clock and the 2D panels keep the display rate.
 */
import { HUMANOID } from '../../core/character/humanoid.ts';
import { BODY_FRAME_STRIDE } from '../../core/character/layout.ts';
import { ATTACKER_COLOUR, GHOST_COLOUR, SEGMENT_COLOURS, SIM1_COLOUR, SIM2_COLOUR } from '../colours.ts';
import { Playback } from '../playback.ts';
import { sampleBodies } from '../sampling.ts';
import { CharacterView } from './character-view.ts';
import { FacingRow } from './facing-row.ts';
import { Figure1Painter } from './figure1-painter.ts';
import type { FramesMessage, FromRender, GhostMessage, PlaybackCommand, SimulationGhost, SimulationGhosts, Sizes, ToRender } from './protocol.ts';
import { Stage } from './stage.ts';
import { TimelinePainter } from './timeline-painter.ts';

const nextFrame: (cb: (t: number) => void) => void =
  typeof requestAnimationFrame === 'function' ? (cb) => requestAnimationFrame(cb) : (cb) => setTimeout(() => cb(performance.now()), 16);

/** 3D frames costlier than this (ms) mark a renderer that is the bottleneck. */
const SLOW_FRAME_MS = 40;
/** Rest between such frames, as a fraction of their cost. */
const REST_FRACTION = 0.5;
/** How often the clock is reported to the page, ms. */
const CLOCK_MS = 100;

export class RenderScene {
  private stage: Stage | null = null;
  private recipient: CharacterView | null = null;
  private attacker: CharacterView | null = null;
  private ghostView: CharacterView | null = null;
  private row: FacingRow | null = null;
  private plot: Figure1Painter | null = null;
  private timeline: TimelinePainter | null = null;
  private shown: FramesMessage | null = null;
  private ghost: GhostMessage | null = null;
  /** Simulation 1's and 2's ghosts: their views, the shown result's passes, whether each is wanted, and each one's pelvis as last drawn (null: hidden). */
  private simViews: [CharacterView, CharacterView] | null = null;
  private sims: SimulationGhosts = { sim1: null, sim2: null };
  private simsWanted: [boolean, boolean] = [false, false];
  /** Pelvis x y z of each ghost, and whether it was shown: in the frame being presented, and in the last one on screen (reported with the clock). */
  private readonly simsPresenting = { on: [false, false], at: [new Float64Array(3), new Float64Array(3)] };
  private readonly simsDrawn = { on: [false, false], at: [new Float64Array(3), new Float64Array(3)] };
  private readonly playback = new Playback();
  private readonly scratch = new Float32Array(BODY_FRAME_STRIDE);
  private running = false;
  private lastTick = 0;
  private lastClock = 0;
  private frames = 0;
  private lastStats = 0;
  private frameMs = 0;
  /** 3D frames drawn per second of wall time, over the last second or so. */
  private renderFps = 0;
  private fpsFrames = 0;
  private fpsSince = 0;
  /** Smoothed cost of one 3D frame, ms, and when the next one may start. */
  private cost = 0;
  private lastDraw = 0;
  private notBefore = 0;
  private dirty = true;
  private drawnTime = -1;
  private commands = 0;
  private drawnCommands = 0;
  private labelsSent = -1;
  /** The frame drawn last (its time and commands), until the next animation frame says it reached the screen. */
  private presenting = false;
  private presentingTime = -1;
  private presentingCommands = 0;

  constructor(private readonly post: (m: FromRender) => void) {}

  handle(m: ToRender): void {
    try {
      this.apply(m);
    } catch (err) {
      this.post({ type: 'error', message: `Burst.Render: ${m.type}: ${err instanceof Error ? err.message : String(err)}` });
    }
  }

  private resize(sizes: Sizes, pixelRatio: number): void {
    this.stage!.resize(sizes.view.width, sizes.view.height, pixelRatio);
    this.plot!.setSize(sizes.plot.width, sizes.plot.height);
    this.timeline!.setSize(sizes.timeline.width, sizes.timeline.height);
    this.row!.setSize(sizes.strip.width, sizes.strip.height);
    this.dirty = true;
  }

  private apply(m: ToRender): void {
    if (m.type === 'init') {
      const stage = new Stage(m.canvas, m.sizes.view.width, m.sizes.view.height, m.pixelRatio);
      this.recipient = new CharacterView(HUMANOID, { colour: SEGMENT_COLOURS[0]! });
      this.attacker = new CharacterView(HUMANOID, { colour: ATTACKER_COLOUR });
      this.ghostView = new CharacterView(HUMANOID, { colour: GHOST_COLOUR, opacity: 0.4 });
      this.ghostView.visible = false;
      this.row = new FacingRow(HUMANOID, m.strip);
      // translucent, no shadows: they show where each pass took the body without hiding the response
      this.simViews = [
        new CharacterView(HUMANOID, { colour: SIM1_COLOUR, opacity: 0.45 }),
        new CharacterView(HUMANOID, { colour: SIM2_COLOUR, opacity: 0.45 }),
      ];
      for (const v of this.simViews) v.visible = false;
      stage.scene.add(this.recipient.group, this.attacker.group, this.ghostView.group, this.simViews[0].group, this.simViews[1].group);
      this.stage = stage;
      this.plot = new Figure1Painter(m.plot);
      this.timeline = new TimelinePainter(m.timeline);
      this.resize(m.sizes, m.pixelRatio);
      this.post({ type: 'ready' });
      this.start();
      return;
    }
    const stage = this.stage;
    if (!stage) throw new Error('not initialised (expected an init message first)');
    switch (m.type) {
      case 'resize':
        this.resize(m.sizes, m.pixelRatio);
        break;
      case 'shown':
        this.shown = m.frames;
        this.playback.setDuration(m.frames.duration, m.frames.fps);
        this.timeline!.setMarks(m.marks);
        this.plot!.setData(m.plot);
        this.sims = m.sims;
        stage.followShadow(m.frames.focus.x, m.frames.focus.z, m.frames.focus.radius);
        this.reportClock();
        break;
      case 'row-clear':
        this.row!.clear();
        break;
      case 'row-result':
        this.row!.setResult(m.facingDeg, m.frames);
        break;
      case 'row-visible':
        this.row!.visible = m.visible;
        this.row!.invalidate();
        break;
      case 'row-facing':
        this.row!.current = m.facingDeg;
        this.row!.invalidate();
        break;
      case 'ghost':
        this.ghost = m.ghost;
        this.ghostView!.visible = m.ghost !== null;
        if (m.ghost) {
          this.ghostView!.group.rotation.y = m.ghost.yaw;
          this.ghostView!.group.position.set(m.ghost.x, 0, m.ghost.z);
        }
        break;
      case 'sims-visible':
        this.simsWanted = [m.sim1, m.sim2];
        break;
      case 'playback':
        this.commands++;
        this.command(m.command);
        this.reportClock();
        break;
      case 'camera':
        stage.setCamera(m.camera);
        break;
      case 'crash':
        // thrown outside handle()'s try, so that it reaches the worker's error handler
        setTimeout(() => {
          throw new Error('Burst.Render: crash requested by the page (test hook)');
        });
        break;
    }
    this.dirty = true;
  }

  private command(c: PlaybackCommand): void {
    const p = this.playback;
    switch (c.op) {
      case 'toggle': p.toggle(); break;
      case 'play': p.playing = true; break;
      case 'pause': p.playing = false; break;
      case 'step': p.step(c.value); break;
      case 'seek':
        if (c.pause) p.playing = false;
        p.seek(c.value);
        break;
      case 'speed': p.speed = c.value; break;
      case 'loop': p.loop = c.value; break;
    }
  }

  private reportClock(): void {
    const p = this.playback;
    this.post({
      type: 'clock', time: p.time, duration: p.duration, fps: p.fps, playing: p.playing, speed: p.speed, played: p.played,
      renderFps: this.renderFps, frames: this.frames, drawnTime: this.drawnTime, drawnCommands: this.drawnCommands,
      stripRenders: this.row?.renders ?? 0,
      simsDrawn: { sim1: this.drawnPelvis(0), sim2: this.drawnPelvis(1) },
    });
  }

  private start(): void {
    if (this.running) return;
    this.running = true;
    this.lastTick = this.fpsSince = performance.now();
    const loop = (): void => {
      this.tick(performance.now());
      nextFrame(loop);
    };
    nextFrame(loop);
  }

  private tick(now: number): void {
    // the worker's animation frames wait for the last one to be presented: it is on screen now
    if (this.presenting) {
      this.drawnTime = this.presentingTime;
      this.drawnCommands = this.presentingCommands;
      for (let i = 0; i < 2; i++) {
        this.simsDrawn.on[i] = this.simsPresenting.on[i]!;
        this.simsDrawn.at[i]!.set(this.simsPresenting.at[i]!);
      }
      this.presenting = false;
    }
    // real time: the wall time since the last tick, however long a frame took (Playback caps a gap)
    const dt = Math.max(0, (now - this.lastTick) / 1000);
    this.lastTick = now;
    const before = this.playback.time;
    this.playback.advance(dt);
    const t = this.playback.time;
    if (t !== before) this.dirty = true;
    this.timeline!.draw(t);
    this.plot!.draw(t);
    const labels = this.plot!.labelsVersion + 1000 * this.timeline!.labelsVersion;
    if (labels !== this.labelsSent) {
      this.labelsSent = labels;
      this.post({ type: 'labels', plot: this.plot!.labels, timeline: this.timeline!.labels, plotSize: this.plot!.size });
    }
    if (now - this.fpsSince >= 1000) {
      // 3D frames per second of wall time; a paused, unchanging view draws none
      this.renderFps = (1000 * this.fpsFrames) / (now - this.fpsSince);
      this.fpsSince = now;
      this.fpsFrames = 0;
    }
    if (now - this.lastClock > CLOCK_MS) {
      this.lastClock = now;
      this.reportClock();
    }
    if (this.dirty && now >= this.notBefore) this.draw3d(t, now);
    // the Figure 2 strip's stills: drawn only when a result or the view direction changed
    this.row!.draw(this.stage!.renderer, this.stage!.camera.quaternion, now);
  }

  /**
   * Shows a simulation's ghost at scene time t if it is wanted and t lies within its pass (from
   * the impact to its last frame), hides it otherwise (ghost i: 0 simulation 1, 1 simulation 2).
   */
  private poseSim(i: number, sim: SimulationGhost | null, t: number): void {
    const view = this.simViews![i]!;
    const local = sim ? t - sim.from : -1;
    const on = this.simsWanted[i]! && sim !== null && local >= -1e-6 && local <= (sim.frameCount - 1) / sim.fps + 1e-6;
    view.visible = on;
    this.simsPresenting.on[i] = on;
    if (!on) return;
    const out = this.scratch;
    sampleBodies(sim!.bodies, sim!.frameCount, sim!.fps, Math.max(0, local), out);
    view.setBodyFrame(out);
    this.simsPresenting.at[i]!.set(out.subarray(0, 3));
  }

  private drawnPelvis(i: number): [number, number, number] | null {
    const a = this.simsDrawn.at[i]!;
    return this.simsDrawn.on[i] ? [a[0]!, a[1]!, a[2]!] : null;
  }

  private draw3d(t: number, now: number): void {
    this.dirty = false;
    const stage = this.stage!;
    const s = this.shown;
    const out = this.scratch;
    if (s) {
      sampleBodies(s.recipient, s.frameCount, s.fps, t, out);
      this.recipient!.setBodyFrame(out);
      sampleBodies(s.attacker, s.frameCount, s.fps, t, out);
      this.attacker!.setBodyFrame(out);
      const seg = s.segment ? s.segment[Math.min(s.frameCount - 1, Math.round(t * s.fps))]! : 0;
      this.recipient!.setColour(SEGMENT_COLOURS[seg] ?? SEGMENT_COLOURS[0]!);
    }
    const g = this.ghost;
    if (g) {
      sampleBodies(g.bodies, g.frameCount, g.fps, g.clipTime + (t - g.sceneTime), out);
      this.ghostView!.setBodyFrame(out);
    }
    for (let i = 0; i < 2; i++) this.poseSim(i, i === 0 ? this.sims.sim1 : this.sims.sim2, t);
    const t0 = performance.now();
    stage.render();
    this.frames++;
    this.fpsFrames++;
    this.presenting = true;
    this.presentingTime = t;
    this.presentingCommands = this.commands;
    if (this.frames === 1) {
      // Let the first picture reach the screen before the page shows the canvas.
      stage.renderer.getContext().finish();
      setTimeout(() => this.post({ type: 'drawn' }), 150);
    }
    this.frameMs = 0.9 * this.frameMs + 0.1 * (performance.now() - t0);
    // the cost of a frame: the time since the last one, less the rest we imposed
    if (this.lastDraw > 0) {
      const c = Math.max(1, now - this.lastDraw - Math.max(0, this.notBefore - this.lastDraw));
      this.cost = this.cost === 0 ? c : 0.8 * this.cost + 0.2 * c;
    }
    this.lastDraw = now;
    this.notBefore = this.cost > SLOW_FRAME_MS ? now + this.cost * REST_FRACTION : 0;
    if (now - this.lastStats > 1000) {
      this.lastStats = now;
      this.post({ type: 'stats', frames: this.frames, pixelRatio: stage.renderer.getPixelRatio(), frameMs: this.frameMs, intervalMs: this.cost });
    }
  }
}
