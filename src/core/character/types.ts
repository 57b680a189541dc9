/**
 * The data that defines a character's bodies: read by the physics (to build the btMultiBody), by
 * the search (masses for the centre of mass) and by the page (shapes to draw).
 *
 * All vectors are in the body's own frame (see layout.ts: in the rest pose every body frame is
 * aligned with the world, Y up, facing +Z), in metres; masses in kilograms; inertias in kg m^2.
 */
export type Vec3 = [number, number, number];

export type BodyShape =
  | {
      kind: 'capsule';
      /** Centre of the capsule, in the body frame. */
      center: Vec3;
      /** The body-frame axis the capsule lies along. */
      axis: 'x' | 'y' | 'z';
      radius: number;
      /** Half the length of the cylindrical part (the total length is 2 * (halfLength + radius)). */
      halfLength: number;
    }
  | {
      kind: 'box';
      center: Vec3;
      halfExtents: Vec3;
    };

export interface BodyDefinition {
  name: string;
  /** Parent body index; -1 for the root. */
  parent: number;
  /** The joint pivot (this body's frame origin) in the parent's body frame, rest pose. Root: [0,0,0]. */
  jointOffset: Vec3;
  /** kg, > 0 */
  mass: number;
  /** Centre of mass in the body frame. */
  com: Vec3;
  /** Principal moments about the centre of mass, along the body-frame axes (kg m^2, each > 0). */
  inertia: Vec3;
  shape: BodyShape;
}

export interface CharacterDefinition {
  name: string;
  /** In BODY_NAMES order (layout.ts). */
  bodies: BodyDefinition[];
  /** Total mass, kg: the sum of the bodies' masses. */
  totalMass: number;
}
