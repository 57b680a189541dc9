/**
 * The paper's Figure 2 as a strip of eight small views, out of the main scene: one pair of clips,
 * the recipient's facing every 45 degrees, each response drawn in its own cell as a still of three
 * moments over each other: the impact (faint, with the faint attacker), the end of the transition
 * (faint) and a little after it (solid), each coloured by its segment. The results are computed
 * in the background after the main one.
 *
 * The cells are drawn by the main renderer side by side into one small render target, read back
 * in one go and put into the strip's 2D canvas (a transferred OffscreenCanvas beside the timeline),
 * so the strip needs no second WebGL context and never clutters the fight. Being stills, they are
 * drawn again only when a result, the strip's size or outline, or the view direction changes (each
 * cell looks at its fight from the main camera's direction), at most every STRIP_MS: never just
 * because the playhead moved, so playback costs the strip nothing (a read-back stalls a software
 * rasteriser). DOM-free; allocates nothing per frame after the first.
 */
import * as THREE from 'three';
import { BODY_FRAME_STRIDE } from '../../core/character/layout.ts';
import type { CharacterDefinition } from '../../core/character/types.ts';
import { ATTACKER_COLOUR, SEGMENT_COLOURS } from '../colours.ts';
import { ROW_FACINGS_DEG } from '../row-layout.ts';
import { sampleBodies } from '../sampling.ts';
import type { AnyCanvas } from './canvas.ts';
import { CharacterView } from './character-view.ts';
import type { FramesMessage } from './protocol.ts';

/** A cell's moments: the impact, the end of the transition, and STILL_AFTER seconds after it. */
const MOMENTS = 3;

interface Slot {
  facingDeg: number;
  /** The recipient at each moment (the first two faint, the last solid), and the attacker at the impact. */
  recipients: CharacterView[];
  attacker: CharacterView;
  shown: FramesMessage | null;
  /** The fight's centre on the ground (x, z) and the half-size of what the cell must hold, metres. */
  centre: [number, number];
  radius: number;
}

type Ctx2D = CanvasRenderingContext2D | OffscreenCanvasRenderingContext2D;

/** Linear to sRGB, per 8-bit value: the render target holds linear colour. */
const TO_SRGB = new Uint8ClampedArray(256);
for (let i = 0; i < 256; i++) {
  const c = i / 255;
  TO_SRGB[i] = Math.round(255 * (c <= 0.0031308 ? 12.92 * c : 1.055 * Math.pow(c, 1 / 2.4) - 0.055));
}

/** Least wall time between two redraws of the strip, ms. */
const STRIP_MS = 150;
/** The solid figure's moment after the transition's end, seconds. */
const STILL_AFTER = 0.6;

export class FacingRow {
  readonly scene = new THREE.Scene();
  private readonly slots: Slot[];
  private readonly frame = new Float32Array(BODY_FRAME_STRIDE);
  private readonly camera = new THREE.PerspectiveCamera(35, 1, 0.05, 60);
  private readonly ctx: Ctx2D;
  private target: THREE.WebGLRenderTarget | null = null;
  private pixels = new Uint8Array(4);
  private image: ImageData | null = null;
  private width = 1;
  private height = 1;
  visible = true;
  private drawnAt = -Infinity;
  private readonly drawnView = new THREE.Quaternion(NaN, NaN, NaN, NaN);
  private dirty = true;
  /** Times the strip was drawn (a test reads it: playback alone must not draw it). */
  renders = 0;
  /** The facing the main response has (its cell is outlined), degrees. */
  current = 0;

  constructor(def: CharacterDefinition, private readonly canvas: AnyCanvas) {
    this.ctx = canvas.getContext('2d') as Ctx2D;
    this.scene.background = new THREE.Color(0x262a31);
    this.scene.add(new THREE.HemisphereLight(0xdde6ff, 0x3a3128, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 2.0);
    sun.position.set(3, 7, 4);
    this.scene.add(sun);
    const ground = new THREE.Mesh(new THREE.CircleGeometry(3, 32), new THREE.MeshStandardMaterial({ color: 0x3b4048, roughness: 0.95 }));
    ground.rotation.x = -Math.PI / 2;
    this.scene.add(ground);
    this.slots = ROW_FACINGS_DEG.map((facingDeg) => {
      const recipients = Array.from({ length: MOMENTS }, (_, k) =>
        new CharacterView(def, { colour: SEGMENT_COLOURS[0]!, castShadow: false, opacity: k === MOMENTS - 1 ? 1 : 0.38 }));
      const attacker = new CharacterView(def, { colour: ATTACKER_COLOUR, opacity: 0.45 });
      for (const v of [...recipients, attacker]) {
        v.visible = false;
        this.scene.add(v.group);
      }
      return { facingDeg, recipients, attacker, shown: null, centre: [0, 0], radius: 1 };
    });
  }

  /** The strip's size, CSS pixels (one cell is an eighth of its width). */
  setSize(width: number, height: number): void {
    this.width = Math.max(8, Math.round(width));
    this.height = Math.max(1, Math.round(height));
    this.canvas.width = this.width;
    this.canvas.height = this.height;
    this.target?.dispose();
    this.target = null;
    this.dirty = true;
  }

  /** Drops every slot's result (the controls changed). */
  clear(): void {
    for (const s of this.slots) s.shown = null;
    this.dirty = true;
  }

  /** Redraws the strip at the next chance (its outline moved). */
  invalidate(): void {
    this.dirty = true;
  }

  /** Number of slots with a result. */
  get filled(): number {
    return this.slots.filter((s) => s.shown).length;
  }

  get size(): number {
    return this.slots.length;
  }

  /** A facing's response: its cell's still is posed now, once (the moments, the colours, the framing). */
  setResult(facingDeg: number, shown: FramesMessage): void {
    const s = this.slots.find((q) => q.facingDeg === facingDeg);
    if (!s) return;
    s.shown = shown;
    const times = momentsOf(shown);
    let x0 = Infinity, x1 = -Infinity, z0 = Infinity, z1 = -Infinity;
    const grow = (f: Float32Array): void => {
      for (let o = 0; o < BODY_FRAME_STRIDE; o += 7) {
        x0 = Math.min(x0, f[o]!); x1 = Math.max(x1, f[o]!);
        z0 = Math.min(z0, f[o + 2]!); z1 = Math.max(z1, f[o + 2]!);
      }
    };
    for (let k = 0; k < MOMENTS; k++) {
      const t = times[k]!;
      sampleBodies(shown.recipient, shown.frameCount, shown.fps, t, this.frame);
      s.recipients[k]!.setBodyFrame(this.frame);
      grow(this.frame);
      const seg = shown.segment ? shown.segment[Math.min(shown.frameCount - 1, Math.round(t * shown.fps))]! : 0;
      s.recipients[k]!.setColour(SEGMENT_COLOURS[seg] ?? SEGMENT_COLOURS[0]!);
    }
    sampleBodies(shown.attacker, shown.frameCount, shown.fps, times[0]!, this.frame);
    s.attacker.setBodyFrame(this.frame);
    grow(this.frame);
    // each fight re-centred on its cell's origin, framed to hold every moment
    s.centre = [(x0 + x1) / 2, (z0 + z1) / 2];
    s.radius = Math.max(x1 - x0, z1 - z0) / 2 + 0.35;
    for (const v of [...s.recipients, s.attacker]) v.group.position.set(-s.centre[0], 0, -s.centre[1]);
    this.dirty = true;
  }

  /**
   * Draws every cell's still seen along `view` (the main camera's rotation), if anything it shows
   * changed since the last time and STRIP_MS have passed since; otherwise does nothing.
   */
  draw(renderer: THREE.WebGLRenderer, view: THREE.Quaternion, now: number): void {
    if (!this.visible) return;
    if (!this.dirty && this.drawnView.equals(view)) return;
    if (now - this.drawnAt < STRIP_MS) return;
    this.dirty = false;
    this.drawnAt = now;
    this.drawnView.copy(view);
    this.renders++;
    const n = this.slots.length;
    const cw = Math.floor(this.width / n), ch = this.height;
    if (cw < 4) return;
    if (!this.target) {
      this.target = new THREE.WebGLRenderTarget(n * cw, ch, { depthBuffer: true });
      // each cell clears and draws only its own part (three takes the scissor test from the target)
      this.target.scissorTest = true;
      this.pixels = new Uint8Array(4 * n * cw * ch);
      this.image = new ImageData(n * cw, ch);
    }
    const ctx = this.ctx, img = this.image!, px = this.pixels;
    ctx.fillStyle = '#17191d';
    ctx.fillRect(0, 0, this.width, this.height);
    const back = _f.set(0, 0, 1).applyQuaternion(view);
    this.camera.aspect = cw / ch;
    this.camera.quaternion.copy(view);
    this.camera.updateProjectionMatrix();
    const previous = renderer.getRenderTarget();
    let any = false;
    for (let k = 0; k < n; k++) {
      const s = this.slots[k]!;
      const sh = s.shown;
      const x0 = k * cw;
      if (!sh) {
        ctx.fillStyle = '#20242b';
        ctx.fillRect(x0 + 1, 0, cw - 2, ch);
        continue;
      }
      for (const o of this.slots) setVisible(o, o === s);
      // far enough to hold a standing figure's height and the fight's width, looking at its middle
      const tv = Math.tan((this.camera.fov * Math.PI) / 360);
      const d = Math.max(1.1 / tv, s.radius / (tv * this.camera.aspect));
      this.camera.position.set(back.x * d, 0.9 + back.y * d, back.z * d);
      // a render target's viewport and scissor are in its own pixels (no pixel ratio)
      this.target.viewport.set(x0, 0, cw, ch);
      this.target.scissor.set(x0, 0, cw, ch);
      renderer.setRenderTarget(this.target);
      renderer.render(this.scene, this.camera);
      any = true;
    }
    if (any) {
      // one read-back for every cell: bottom-up rows to top-down, linear to sRGB
      const W = n * cw;
      renderer.readRenderTargetPixels(this.target, 0, 0, W, ch, px);
      const out = img.data;
      for (let y = 0; y < ch; y++) {
        const src = (ch - 1 - y) * W * 4, dst = y * W * 4;
        for (let i = 0; i < W * 4; i += 4) {
          out[dst + i] = TO_SRGB[px[src + i]!]!;
          out[dst + i + 1] = TO_SRGB[px[src + i + 1]!]!;
          out[dst + i + 2] = TO_SRGB[px[src + i + 2]!]!;
          out[dst + i + 3] = 255;
        }
      }
      for (let k = 0; k < n; k++) {
        const s = this.slots[k]!;
        if (!s.shown) continue;
        const x0 = k * cw;
        ctx.putImageData(img, 0, 0, x0 + 1, 0, cw - 2, ch);
        if (s.facingDeg === this.current) {
          ctx.strokeStyle = '#ffd34d';
          ctx.lineWidth = 2;
          ctx.strokeRect(x0 + 2, 1, cw - 4, ch - 2);
        }
      }
    }
    this.target.viewport.set(0, 0, n * cw, ch);
    this.target.scissor.set(0, 0, n * cw, ch);
    renderer.setRenderTarget(previous);
    for (const o of this.slots) setVisible(o, false);
  }
}

function setVisible(s: Slot, v: boolean): void {
  for (const r of s.recipients) r.visible = v;
  s.attacker.visible = v;
}

/**
 * A response's three moments, seconds: the impact (the first frame off the "before" segment),
 * the transition's end (the first "after" frame) and STILL_AFTER past it, within the response;
 * without a transition, its middle three quarters.
 */
function momentsOf(m: FramesMessage): [number, number, number] {
  const seg = m.segment, n = m.frameCount, end = m.duration;
  let a = -1, b = -1;
  for (let i = 0; seg && i < n; i++) {
    if (a < 0 && seg[i] !== 0) a = i;
    if (seg[i] === 2) { b = i; break; }
  }
  if (a < 0) return [0.125 * end, 0.5 * end, 0.875 * end];
  const ta = a / m.fps, tb = b >= 0 ? b / m.fps : Math.min(end, ta + 0.3);
  return [ta, tb, Math.min(end, tb + STILL_AFTER)];
}

const _f = new THREE.Vector3();
