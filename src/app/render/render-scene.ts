/**
 * Everything the 3D view draws, driven by ToRender messages: the stage, the recipient (coloured by
 * segment), the attacker, the ghost of a picked candidate and the Figure 2 row. DOM-free: it runs
 * in the render worker, or on the page when OffscreenCanvas is missing. Draws at most once per
 * animation frame, from the newest time and camera; allocates nothing per frame.
 */
import { HUMANOID } from '../../core/character/humanoid.ts';
import { BODY_FRAME_STRIDE } from '../../core/character/layout.ts';
import { ATTACKER_COLOUR, GHOST_COLOUR, SEGMENT_COLOURS } from '../colours.ts';
import { sampleBodies } from '../sampling.ts';
import { CharacterView } from './character-view.ts';
import { FacingRow } from './facing-row.ts';
import type { CameraMessage, FramesMessage, FromRender, GhostMessage, ToRender } from './protocol.ts';
import { Stage } from './stage.ts';

const nextFrame: (cb: () => void) => void =
  typeof requestAnimationFrame === 'function' ? (cb) => requestAnimationFrame(cb) : (cb) => setTimeout(cb, 16);

export class RenderScene {
  private stage: Stage | null = null;
  private recipient: CharacterView | null = null;
  private attacker: CharacterView | null = null;
  private ghostView: CharacterView | null = null;
  private row: FacingRow | null = null;
  private shown: FramesMessage | null = null;
  private ghost: GhostMessage | null = null;
  private time = 0;
  private camera: CameraMessage | null = null;
  private scheduled = false;
  private frames = 0;
  private lastStats = 0;
  private frameMs = 0;
  private readonly scratch = new Float32Array(BODY_FRAME_STRIDE);

  constructor(private readonly post: (m: FromRender) => void) {}

  handle(m: ToRender): void {
    try {
      this.apply(m);
    } catch (err) {
      this.post({ type: 'error', message: `Burst.Render: ${m.type}: ${err instanceof Error ? err.message : String(err)}` });
    }
  }

  private apply(m: ToRender): void {
    if (m.type === 'init') {
      const stage = new Stage(m.canvas, m.width, m.height, m.pixelRatio);
      this.recipient = new CharacterView(HUMANOID, { colour: SEGMENT_COLOURS[0]! });
      this.attacker = new CharacterView(HUMANOID, { colour: ATTACKER_COLOUR });
      this.ghostView = new CharacterView(HUMANOID, { colour: GHOST_COLOUR, opacity: 0.4 });
      this.ghostView.visible = false;
      this.row = new FacingRow(HUMANOID);
      stage.scene.add(this.recipient.group, this.attacker.group, this.ghostView.group, this.row.group);
      this.stage = stage;
      this.post({ type: 'ready' });
      return;
    }
    const stage = this.stage;
    if (!stage) throw new Error('not initialised (expected an init message first)');
    switch (m.type) {
      case 'resize':
        stage.resize(m.width, m.height, m.pixelRatio);
        break;
      case 'shown':
        this.shown = m.frames;
        stage.followShadow(m.frames.focus.x, m.frames.focus.z, m.frames.focus.radius);
        break;
      case 'row-clear':
        this.row!.clear();
        break;
      case 'row-result':
        this.row!.setResult(m.facingDeg, m.frames);
        break;
      case 'row-visible':
        this.row!.group.visible = m.visible;
        break;
      case 'row-place':
        this.row!.placeBehind(m.x, m.z);
        break;
      case 'ghost':
        this.ghost = m.ghost;
        this.ghostView!.visible = m.ghost !== null;
        if (m.ghost) {
          this.ghostView!.group.rotation.y = m.ghost.yaw;
          this.ghostView!.group.position.set(m.ghost.x, 0, m.ghost.z);
        }
        break;
      case 'frame':
        this.time = m.time;
        if (m.camera) this.camera = m.camera;
        if (!this.scheduled) {
          this.scheduled = true;
          nextFrame(() => this.draw());
        }
        break;
    }
  }

  private draw(): void {
    this.scheduled = false;
    const stage = this.stage!;
    const t0 = performance.now();
    if (this.camera) {
      stage.setCamera(this.camera);
      this.camera = null;
    }
    const t = this.time;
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
    this.row!.update(t);
    stage.render();
    this.frames++;
    this.frameMs = 0.9 * this.frameMs + 0.1 * (performance.now() - t0);
    if (t0 - this.lastStats > 1000) {
      this.lastStats = t0;
      this.post({ type: 'stats', frames: this.frames, pixelRatio: stage.renderer.getPixelRatio(), frameMs: this.frameMs });
    }
  }
}
