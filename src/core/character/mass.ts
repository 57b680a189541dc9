/**
 * Mass properties of the primitive shapes the character is built from: uniform density, principal
 * moments about the centre of mass along the shape's own axes. Units: metres, kilograms, kg m^2.
 */
import type { BodyShape, Vec3 } from './types.ts';

/** Volume of a shape, m^3. */
export function shapeVolume(shape: BodyShape): number {
  if (shape.kind === 'box') {
    const [hx, hy, hz] = shape.halfExtents;
    return 8 * hx * hy * hz;
  }
  const r = shape.radius;
  const h = 2 * shape.halfLength;
  return Math.PI * r * r * h + (4 / 3) * Math.PI * r * r * r;
}

/**
 * Principal moments of inertia (kg m^2) about the shape's centre, along the body-frame x, y, z axes,
 * for the given total mass. A capsule is a cylinder plus two hemispheres (each hemisphere's own
 * centroid sits 3r/8 from the flat face, hence the 3hr/8 term from the parallel-axis theorem).
 */
export function shapeInertia(shape: BodyShape, mass: number): Vec3 {
  if (shape.kind === 'box') {
    const x = 2 * shape.halfExtents[0];
    const y = 2 * shape.halfExtents[1];
    const z = 2 * shape.halfExtents[2];
    return [(mass / 12) * (y * y + z * z), (mass / 12) * (x * x + z * z), (mass / 12) * (x * x + y * y)];
  }
  const r = shape.radius;
  const h = 2 * shape.halfLength;
  const vCyl = Math.PI * r * r * h;
  const vHemi = (2 / 3) * Math.PI * r * r * r;
  const density = mass / (vCyl + 2 * vHemi);
  const mCyl = density * vCyl;
  const mHemi = density * vHemi;
  const along = (mCyl * r * r) / 2 + 2 * mHemi * ((2 * r * r) / 5);
  const across =
    mCyl * ((h * h) / 12 + (r * r) / 4) + 2 * mHemi * ((2 * r * r) / 5 + (h * h) / 4 + (3 * h * r) / 8);
  if (shape.axis === 'x') return [along, across, across];
  if (shape.axis === 'y') return [across, along, across];
  return [across, across, along];
}
