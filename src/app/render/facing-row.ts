/**
 * The paper's Figure 2 as a strip of eight small views, out of the main scene: one pair of clips,
 * the recipient's facing every 45 degrees, each response drawn in its own cell (the recipient
 * coloured by segment, the attacker faint) in step with the main playhead. The results are
 * computed in the background after the main one.
 *
 * The cells are drawn by the main renderer side by side into one small render target, read back
 * in one go and put into the strip's 2D canvas (a transferred OffscreenCanvas beside the timeline),
 * so the strip needs no second WebGL context and never clutters the fight; it is redrawn at most
 * every STRIP_MS (a read-back stalls a software rasteriser, which the page's thread would feel). Each cell looks at its fight from the main
 * camera's direction. DOM-free; allocates nothing per frame after the first.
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

interface Slot {
  facingDeg: number;
  recipient: CharacterView;
  attacker: CharacterView;
  shown: FramesMessage | null;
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
  private drawnTime = NaN;
  private dirty = true;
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
      const recipient = new CharacterView(def, { colour: SEGMENT_COLOURS[0]!, castShadow: false });
      const attacker = new CharacterView(def, { colour: ATTACKER_COLOUR, opacity: 0.45 });
      recipient.visible = attacker.visible = false;
      this.scene.add(recipient.group, attacker.group);
      return { facingDeg, recipient, attacker, shown: null };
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

  setResult(facingDeg: number, shown: FramesMessage): void {
    const s = this.slots.find((q) => q.facingDeg === facingDeg);
    if (!s) return;
    s.shown = shown;
    // each fight re-centred on its cell's origin
    s.recipient.group.position.set(-shown.focus.x, 0, -shown.focus.z);
    s.attacker.group.position.set(-shown.focus.x, 0, -shown.focus.z);
    this.dirty = true;
  }

  /** Draws every cell at scene time `time` (seconds, clamped to each result), seen along `view` (the main camera's rotation). */
  draw(renderer: THREE.WebGLRenderer, time: number, view: THREE.Quaternion, now: number): void {
    if (!this.visible) return;
    if (!this.dirty && (time === this.drawnTime || now - this.drawnAt < STRIP_MS)) return;
    this.dirty = false;
    this.drawnAt = now;
    this.drawnTime = time;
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
      for (const o of this.slots) o.recipient.visible = o.attacker.visible = o === s;
      const t = Math.min(time, sh.duration);
      sampleBodies(sh.recipient, sh.frameCount, sh.fps, t, this.frame);
      s.recipient.setBodyFrame(this.frame);
      sampleBodies(sh.attacker, sh.frameCount, sh.fps, t, this.frame);
      s.attacker.setBodyFrame(this.frame);
      const seg = sh.segment ? sh.segment[Math.min(sh.frameCount - 1, Math.round(t * sh.fps))]! : 0;
      s.recipient.setColour(SEGMENT_COLOURS[seg] ?? SEGMENT_COLOURS[0]!);
      // far enough to hold a standing figure's height and the fight's width, looking at its middle
      const tv = Math.tan((this.camera.fov * Math.PI) / 360);
      const d = Math.max(1.1 / tv, (0.75 * sh.focus.radius) / (tv * this.camera.aspect));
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
    for (const o of this.slots) o.recipient.visible = o.attacker.visible = false;
  }
}

const _f = new THREE.Vector3();
