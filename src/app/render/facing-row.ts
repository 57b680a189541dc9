/**
 * The paper's Figure 2: one pair of clips, a row of responses that differ only in the recipient's
 * facing (every 45 degrees). Each slot holds a ghost recipient (coloured by segment) and a faint
 * attacker, re-centred on its slot along a row behind the main fight, and plays in step with the
 * main playhead. The results are computed in the background after the main one.
 */
import * as THREE from 'three';
import { BODY_FRAME_STRIDE } from '../../core/character/layout.ts';
import type { CharacterDefinition } from '../../core/character/types.ts';
import { ATTACKER_COLOUR, SEGMENT_COLOURS } from '../colours.ts';
import { ROW_FACINGS_DEG, rowExtent, slotPosition } from '../row-layout.ts';
import { sampleBodies } from '../sampling.ts';
import { CharacterView } from './character-view.ts';
import type { FramesMessage } from './protocol.ts';

interface Slot {
  facingDeg: number;
  recipient: CharacterView;
  attacker: CharacterView;
  label: THREE.Sprite;
  shown: FramesMessage | null;
}

function labelSprite(text: string): THREE.Sprite {
  // an OffscreenCanvas: the row lives in the render worker, which has no document
  const c = new OffscreenCanvas(128, 48);
  const ctx = c.getContext('2d')!;
  ctx.font = 'bold 30px system-ui, sans-serif';
  ctx.fillStyle = '#e8e8e8';
  ctx.textAlign = 'center';
  ctx.fillText(text, 64, 36);
  const tex = new THREE.CanvasTexture(c as unknown as HTMLCanvasElement);
  tex.colorSpace = THREE.SRGBColorSpace;
  const s = new THREE.Sprite(new THREE.SpriteMaterial({ map: tex, transparent: true, depthWrite: false }));
  s.scale.set(0.6, 0.225, 1);
  return s;
}

export class FacingRow {
  readonly group = new THREE.Group();
  private readonly slots: Slot[];
  private readonly frame = new Float32Array(BODY_FRAME_STRIDE);
  private centre = new THREE.Vector3();

  constructor(def: CharacterDefinition) {
    this.slots = ROW_FACINGS_DEG.map((facingDeg) => {
      const recipient = new CharacterView(def, { colour: SEGMENT_COLOURS[0]!, opacity: 0.55 });
      const attacker = new CharacterView(def, { colour: ATTACKER_COLOUR, opacity: 0.25 });
      const label = labelSprite(`${facingDeg}\u00B0`);
      recipient.visible = attacker.visible = label.visible = false;
      this.group.add(recipient.group, attacker.group, label);
      return { facingDeg, recipient, attacker, label, shown: null };
    });
  }

  /** Drops every slot's result (the controls changed). */
  clear(): void {
    for (const s of this.slots) {
      s.shown = null;
      s.recipient.visible = s.attacker.visible = s.label.visible = false;
    }
  }

  /** Lays the row out behind the main fight, whose centre is (x, z) on the ground. */
  placeBehind(x: number, z: number): void {
    const e = rowExtent(x, z);
    this.centre.set(e.x, 0, e.z);
    this.layout();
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
    s.recipient.visible = s.attacker.visible = s.label.visible = this.group.visible;
    this.layout();
  }

  private layout(): void {
    this.slots.forEach((s, k) => {
      const [sx, sz] = slotPosition(k, this.centre.x, this.centre.z);
      const f = s.shown?.focus;
      const dx = f ? sx - f.x : sx, dz = f ? sz - f.z : sz;
      s.recipient.group.position.set(dx, 0, dz);
      s.attacker.group.position.set(dx, 0, dz);
      s.label.position.set(sx, 2.05, sz);
    });
  }

  /** Poses every filled slot at scene time `time` (seconds, clamped to each result). */
  update(time: number): void {
    if (!this.group.visible) return;
    for (const s of this.slots) {
      const sh = s.shown;
      if (!sh) continue;
      const t = Math.min(time, sh.duration);
      sampleBodies(sh.recipient, sh.frameCount, sh.fps, t, this.frame);
      s.recipient.setBodyFrame(this.frame);
      sampleBodies(sh.attacker, sh.frameCount, sh.fps, t, this.frame);
      s.attacker.setBodyFrame(this.frame);
      const seg = sh.segment ? sh.segment[Math.min(sh.frameCount - 1, Math.round(t * sh.fps))]! : 0;
      s.recipient.setColour(SEGMENT_COLOURS[seg] ?? SEGMENT_COLOURS[0]!);
    }
  }
}
