/**
 * A character drawn from its definition: a capsule or a box per body, matching the physics body
 * (types.ts), posed each frame from one frame of body transforms (layout.ts: BODY_STRIDE floats per
 * body, the body frame origin in metres then its rotation x y z w).
 *
 * All bodies are one skinned mesh with one bone per body and every vertex bound wholly to its
 * body's bone, so a character is one draw call (sixteen meshes would be sixteen, which a software
 * rasteriser feels). Shapes are built in their body frames, so the bind pose is the identity: a
 * vertex lands at bone transform * body-frame position.
 *
 * The head carries a face (a nose and two dark eyes, toward +Z, where the character looks), so
 * a character's facing reads from its head and not only from its feet; the eyes are dark through
 * vertex colours, which multiply the material's colour.
 *
 * The view owns its material and skeleton; the geometry is shared between every view of the same
 * definition. setBodyFrame allocates nothing.
 */
import * as THREE from 'three';
import { mergeGeometries } from 'three/examples/jsm/utils/BufferGeometryUtils.js';
import { BODY_COUNT, BODY_STRIDE } from '../../core/character/layout.ts';
import type { BodyShape, CharacterDefinition } from '../../core/character/types.ts';

const geometries = new WeakMap<CharacterDefinition, THREE.BufferGeometry>();

/** A body's shape as drawn, in its own body frame (metres). */
export function shapeGeometry(shape: BodyShape): THREE.BufferGeometry {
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

/** Vertex colour of every shape but the eyes (white: the material's colour shows as it is). */
function tinted(g: THREE.BufferGeometry, shade: number): THREE.BufferGeometry {
  const n = g.getAttribute('position').count;
  g.setAttribute('color', new THREE.Float32BufferAttribute(new Float32Array(3 * n).fill(shade), 3));
  return g;
}

/** A face on a capsule head, in the head's body frame: a nose at its centre's height and two eyes above it, on its +Z side. */
function faceGeometry(shape: BodyShape): THREE.BufferGeometry[] {
  if (shape.kind !== 'capsule') return [];
  const [cx, cy, cz] = shape.center;
  const r = shape.radius;
  const nose = new THREE.ConeGeometry(0.022, 0.05, 10);
  nose.rotateX(Math.PI / 2); // the cone's tip along +Z
  nose.translate(cx, cy - 0.005, cz + r + 0.018);
  const eyes = [-1, 1].map((side) => {
    const e = new THREE.SphereGeometry(0.016, 10, 8);
    e.translate(cx + side * 0.036, cy + 0.03, cz + r * 0.9);
    return tinted(e, 0.08);
  });
  return [tinted(nose, 1), ...eyes];
}

/** Every body's shape in its own body frame, merged, each vertex bound to its body (skinIndex = body). */
function geometryOf(def: CharacterDefinition): THREE.BufferGeometry {
  let merged = geometries.get(def);
  if (merged) return merged;
  if (def.bodies.length !== BODY_COUNT) {
    throw new Error(`Burst.Render: character "${def.name}": expected ${BODY_COUNT} bodies, got ${def.bodies.length}`);
  }
  const parts = def.bodies.map((body, b) => {
    const pieces = [tinted(shapeGeometry(body.shape), 1), ...(body.name === 'head' ? faceGeometry(body.shape) : [])];
    const g = pieces.length > 1 ? mergeGeometries(pieces) ?? pieces[0]! : pieces[0]!;
    if (g !== pieces[0]) for (const q of pieces) q.dispose();
    const n = g.getAttribute('position').count;
    const index = new Uint16Array(4 * n);
    const weight = new Float32Array(4 * n);
    for (let v = 0; v < n; v++) {
      index[4 * v] = b;
      weight[4 * v] = 1;
    }
    g.setAttribute('skinIndex', new THREE.Uint16BufferAttribute(index, 4));
    g.setAttribute('skinWeight', new THREE.Float32BufferAttribute(weight, 4));
    return g;
  });
  merged = mergeGeometries(parts);
  if (!merged) throw new Error(`Burst.Render: character "${def.name}": could not merge the body shapes`);
  for (const p of parts) p.dispose();
  geometries.set(def, merged);
  return merged;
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
  private readonly bones: THREE.Bone[] = [];
  private readonly mesh: THREE.SkinnedMesh;
  private colour: number;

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
      vertexColors: true,
    });
    this.colour = options.colour;
    const mesh = new THREE.SkinnedMesh(geometryOf(def), this.material);
    for (let b = 0; b < BODY_COUNT; b++) {
      const bone = new THREE.Bone();
      bone.name = def.bodies[b]!.name;
      this.bones.push(bone);
      this.group.add(bone);
    }
    // bones in the bind pose are the identity, so their inverses are too
    const inverses = this.bones.map(() => new THREE.Matrix4());
    mesh.bind(new THREE.Skeleton(this.bones, inverses), new THREE.Matrix4());
    mesh.castShadow = options.castShadow ?? !ghost;
    mesh.receiveShadow = !ghost;
    // the bounds move with the bones; the characters are always near the camera anyway
    mesh.frustumCulled = false;
    this.group.add(mesh);
    this.mesh = mesh;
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
      const bone = this.bones[b]!;
      bone.position.set(frame[o]!, frame[o + 1]!, frame[o + 2]!);
      bone.quaternion.set(frame[o + 3]!, frame[o + 4]!, frame[o + 5]!, frame[o + 6]!);
    }
  }

  set visible(v: boolean) {
    this.group.visible = v;
  }
  get visible(): boolean {
    return this.group.visible;
  }

  /** Frees the material and skeleton; the shared geometry stays for other views. Idempotent. */
  dispose(): void {
    this.group.removeFromParent();
    this.material.dispose();
    this.mesh.skeleton.dispose();
  }
}
