/**
 * The capsule man: Burst's own character drawn as its collision shapes (capsules and boxes, as the
 * physics sees it), for debugging a rig against what Burst computed: draw both, one over the other.
 */
import { BoxGeometry, CapsuleGeometry, Group, Mesh, MeshStandardMaterial, type Material } from 'three';
import { HUMANOID } from '../core/character/humanoid.ts';
import { BODY_FRAME_STRIDE, BODY_STRIDE } from '../core/character/layout.ts';
import type { CharacterDefinition } from '../core/character/types.ts';
import { computeBodyTransforms } from '../core/motion/fk.ts';

const _bodies = new Float64Array(BODY_FRAME_STRIDE);

export class CapsuleMan {
  /** One Group per body (BODY_NAMES order) under `group`; each holds its shape's mesh. */
  readonly group = new Group();
  readonly bodies: Group[];
  readonly character: CharacterDefinition;

  /** `material` defaults to a grey MeshStandardMaterial; dispose() frees the geometries (and the default material). */
  constructor(character: CharacterDefinition = HUMANOID, material?: Material) {
    this.character = character;
    this.group.name = 'Burst capsule man';
    const mat = material ?? new MeshStandardMaterial({ color: 0x9aa4b0, roughness: 0.7 });
    this.#ownMaterial = material ? null : mat;
    this.bodies = character.bodies.map((b) => {
      const g = new Group();
      g.name = b.name;
      const s = b.shape;
      const mesh = s.kind === 'capsule'
        ? new Mesh(new CapsuleGeometry(s.radius, 2 * s.halfLength, 4, 12), mat)
        : new Mesh(new BoxGeometry(2 * s.halfExtents[0], 2 * s.halfExtents[1], 2 * s.halfExtents[2]), mat);
      mesh.position.set(s.center[0], s.center[1], s.center[2]);
      // Three's capsule lies along +Y; Burst's along its body-frame axis.
      if (s.kind === 'capsule' && s.axis === 'x') mesh.rotation.z = Math.PI / 2;
      if (s.kind === 'capsule' && s.axis === 'z') mesh.rotation.x = Math.PI / 2;
      g.add(mesh);
      this.group.add(g);
      return g;
    });
  }

  #ownMaterial: Material | null;

  /** Poses the bodies from a Burst pose (POSE_STRIDE floats at `offset`), Burst's world = three's world. */
  applyPose(pose: ArrayLike<number>, offset = 0): void {
    computeBodyTransforms(this.character, pose, 1, _bodies, offset, 0);
    this.bodies.forEach((g, b) => {
      const o = b * BODY_STRIDE;
      g.position.set(_bodies[o]!, _bodies[o + 1]!, _bodies[o + 2]!);
      g.quaternion.set(_bodies[o + 3]!, _bodies[o + 4]!, _bodies[o + 5]!, _bodies[o + 6]!);
    });
    this.group.updateMatrixWorld(true);
  }

  dispose(): void {
    for (const g of this.bodies) for (const m of g.children) (m as Mesh).geometry.dispose();
    this.#ownMaterial?.dispose();
  }
}
