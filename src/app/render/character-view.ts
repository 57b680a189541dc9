/**
 * A character drawn from its definition: one mesh per body, a capsule or a box matching the
 * physics body (types.ts), posed each frame from one frame of body transforms (layout.ts:
 * BODY_STRIDE floats per body, the body frame origin in metres then its rotation x y z w).
 *
 * The view owns its meshes and its one material; geometries are shared between every view of the
 * same definition. setBodyFrame allocates nothing.
 */
import * as THREE from 'three';
import { BODY_COUNT, BODY_STRIDE } from '../../core/character/layout.ts';
import type { BodyShape, CharacterDefinition } from '../../core/character/types.ts';

const geometries = new WeakMap<CharacterDefinition, THREE.BufferGeometry[]>();

function shapeGeometry(shape: BodyShape): THREE.BufferGeometry {
  let g: THREE.BufferGeometry;
  if (shape.kind === 'capsule') {
    // three's capsule lies along +Y; turn it onto the shape's axis.
    g = new THREE.CapsuleGeometry(shape.radius, 2 * shape.halfLength, 6, 14);
    if (shape.axis === 'x') g.rotateZ(Math.PI / 2);
    else if (shape.axis === 'z') g.rotateX(Math.PI / 2);
  } else {
    const h = shape.halfExtents;
    g = new THREE.BoxGeometry(2 * h[0], 2 * h[1], 2 * h[2]);
  }
  g.translate(shape.center[0], shape.center[1], shape.center[2]);
  return g;
}

function geometriesOf(def: CharacterDefinition): THREE.BufferGeometry[] {
  let list = geometries.get(def);
  if (!list) {
    if (def.bodies.length !== BODY_COUNT) {
      throw new Error(`Burst.App: character "${def.name}": expected ${BODY_COUNT} bodies, got ${def.bodies.length}`);
    }
    list = def.bodies.map((b) => shapeGeometry(b.shape));
    geometries.set(def, list);
  }
  return list;
}

export interface CharacterViewOptions {
  colour: number;
  /** 1 draws a solid character; below 1 draws a ghost (transparent, no shadows). */
  opacity?: number;
  castShadow?: boolean;
}

export class CharacterView {
  /** Add this to the scene; its own transform places the whole character (identity for world poses). */
  readonly group = new THREE.Group();
  readonly material: THREE.MeshStandardMaterial;
  private readonly meshes: THREE.Mesh[] = [];
  private colour = -1;

  constructor(def: CharacterDefinition, options: CharacterViewOptions) {
    const opacity = options.opacity ?? 1;
    const ghost = opacity < 1;
    this.material = new THREE.MeshStandardMaterial({
      color: options.colour,
      roughness: 0.62,
      metalness: 0.05,
      transparent: ghost,
      opacity,
      depthWrite: !ghost,
    });
    this.colour = options.colour;
    const cast = options.castShadow ?? !ghost;
    for (const g of geometriesOf(def)) {
      const mesh = new THREE.Mesh(g, this.material);
      mesh.castShadow = cast;
      mesh.receiveShadow = !ghost;
      mesh.matrixAutoUpdate = false;
      this.meshes.push(mesh);
      this.group.add(mesh);
    }
  }

  /** Sets the material colour (0xRRGGBB) if it changed. */
  setColour(colour: number): void {
    if (colour === this.colour) return;
    this.colour = colour;
    this.material.color.setHex(colour);
  }

  /** Poses every body from BODY_FRAME_STRIDE floats of `frame` starting at `offset` (group-local). */
  setBodyFrame(frame: ArrayLike<number>, offset = 0): void {
    for (let b = 0; b < BODY_COUNT; b++) {
      const o = offset + b * BODY_STRIDE;
      const m = this.meshes[b]!;
      m.position.set(frame[o]!, frame[o + 1]!, frame[o + 2]!);
      m.quaternion.set(frame[o + 3]!, frame[o + 4]!, frame[o + 5]!, frame[o + 6]!);
      m.updateMatrix();
    }
  }

  set visible(v: boolean) {
    this.group.visible = v;
  }
  get visible(): boolean {
    return this.group.visible;
  }

  /** Frees the material; the shared geometries stay for other views. Idempotent. */
  dispose(): void {
    this.group.removeFromParent();
    this.material.dispose();
  }
}
