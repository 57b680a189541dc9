/**
 * Which body of the recipient is under the pointer: a ray from the page's camera through a point
 * of the 3D view, cast against the recipient's body shapes as drawn (render/character-view.ts's
 * geometry, one mesh per body) posed from one frame of the shown body transforms. World frame Y up,
 * metres; the frame is BODY_FRAME_STRIDE floats (layout.ts). Allocates the meshes once.
 */
import * as THREE from 'three';
import { BODY_COUNT, BODY_STRIDE } from '../core/character/layout.ts';
import type { CharacterDefinition } from '../core/character/types.ts';
import { shapeGeometry } from './render/character-view.ts';

export interface BodyPick {
  /** Body index (layout.ts BODY_NAMES). */
  body: number;
  /** Where the ray enters the body's surface, world metres. */
  point: [number, number, number];
  /** The ray's unit direction (the view direction through that point), world. */
  direction: [number, number, number];
}

export class HitPicker {
  private readonly meshes: THREE.Mesh[];
  private readonly group = new THREE.Group();
  private readonly raycaster = new THREE.Raycaster();
  private readonly ndc = new THREE.Vector2();

  constructor(def: CharacterDefinition) {
    const material = new THREE.MeshBasicMaterial({ side: THREE.FrontSide });
    this.meshes = def.bodies.map((b, i) => {
      const m = new THREE.Mesh(shapeGeometry(b.shape), material);
      m.userData.body = i;
      this.group.add(m);
      return m;
    });
  }

  /**
   * The first body the ray through view point (x, y) (CSS pixels from the view's top left, of a
   * view `width` by `height`) meets, with the bodies posed from `frame` at `offset`; null if none.
   */
  pick(camera: THREE.PerspectiveCamera, x: number, y: number, width: number, height: number, frame: ArrayLike<number>, offset: number): BodyPick | null {
    for (let b = 0; b < BODY_COUNT; b++) {
      const o = offset + b * BODY_STRIDE;
      const m = this.meshes[b]!;
      m.position.set(frame[o]!, frame[o + 1]!, frame[o + 2]!);
      m.quaternion.set(frame[o + 3]!, frame[o + 4]!, frame[o + 5]!, frame[o + 6]!);
    }
    this.group.updateMatrixWorld(true);
    camera.updateMatrixWorld();
    this.ndc.set((2 * x) / width - 1, 1 - (2 * y) / height);
    this.raycaster.setFromCamera(this.ndc, camera);
    const hit = this.raycaster.intersectObjects(this.meshes, false)[0];
    if (!hit) return null;
    const d = this.raycaster.ray.direction;
    return { body: hit.object.userData.body as number, point: [hit.point.x, hit.point.y, hit.point.z], direction: [d.x, d.y, d.z] };
  }
}

/**
 * The impulse of a click (N s, world): `size` N s along the view direction `dir`, its vertical
 * part kept to at most a quarter of its horizontal part (a camera looking down would otherwise
 * drive the body into the ground); straight down becomes the camera's horizontal heading, or +Z.
 */
export function clickImpulse(dir: [number, number, number], size: number): [number, number, number] {
  let hx = dir[0], hz = dir[2];
  let h = Math.hypot(hx, hz);
  if (h < 1e-6) { hx = 0; hz = 1; h = 1; }
  hx /= h; hz /= h;
  const vy = Math.max(-0.25, Math.min(0.25, dir[1] / Math.max(h, 1e-6)));
  const n = Math.hypot(1, vy);
  return [(size * hx) / n, (size * vy) / n, (size * hz) / n];
}
