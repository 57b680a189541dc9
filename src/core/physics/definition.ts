/**
 * Turns a CharacterDefinition into the flat numbers bw_character_create reads (BODY_DEF_STRIDE
 * doubles per body), checking every field first so that bad data is refused with its name and value.
 */
import type { CharacterDefinition, Vec3 } from '../character/types.ts';
import {
  BODY_DEF_COM,
  BODY_DEF_FLAGS,
  BODY_DEF_INERTIA,
  BODY_DEF_JOINT_OFFSET,
  BODY_DEF_MASS,
  BODY_DEF_PARENT,
  BODY_DEF_SHAPE,
  BODY_DEF_SHAPE_A,
  BODY_DEF_SHAPE_B,
  BODY_DEF_SHAPE_C,
  BODY_DEF_SHAPE_CENTER,
  BODY_DEF_STRIDE,
  BODY_FLAG_SUPPORT,
  MAX_BODIES,
} from './constants.ts';

function fail(where: string, expected: string, got: unknown): never {
  throw new Error(`Burst.Physics: addCharacter: ${where}: expected ${expected}, got ${String(got)}`);
}

function num(where: string, v: unknown, positive = false, nonNegative = false): number {
  if (typeof v !== 'number' || !Number.isFinite(v)) fail(where, 'a finite number', v);
  if (positive && !(v > 0)) fail(where, 'a number > 0', v);
  if (nonNegative && !(v >= 0)) fail(where, 'a number >= 0', v);
  return v;
}

function vec(where: string, v: Vec3 | undefined, positive = false): Vec3 {
  if (!Array.isArray(v) || v.length !== 3) fail(where, 'three numbers', v);
  return [num(`${where}[0]`, v[0], positive), num(`${where}[1]`, v[1], positive), num(`${where}[2]`, v[2], positive)];
}

/**
 * Encodes `def` for the module. `supportBodies` are the bodies that get the paper's foot contact
 * (penalty with spin friction). Throws `Burst.Physics: addCharacter: bodies[3] (head).mass: ...`.
 */
export function encodeDefinition(def: CharacterDefinition, supportBodies: readonly number[]): Float64Array {
  const bodies = def?.bodies;
  if (!Array.isArray(bodies) || bodies.length < 1 || bodies.length > MAX_BODIES) {
    fail('bodies', `1 to ${MAX_BODIES} bodies`, Array.isArray(bodies) ? `${bodies.length} bodies` : bodies);
  }
  const out = new Float64Array(bodies.length * BODY_DEF_STRIDE);
  for (let b = 0; b < bodies.length; b++) {
    const d = bodies[b]!;
    const at = `bodies[${b}] (${d?.name ?? '?'})`;
    const o = b * BODY_DEF_STRIDE;
    const parent = d.parent;
    if (b === 0 ? parent !== -1 : !(Number.isInteger(parent) && parent >= 0 && parent < b)) {
      fail(`${at}.parent`, b === 0 ? '-1 (the root)' : `an earlier body index (0 to ${b - 1})`, parent);
    }
    out[o + BODY_DEF_PARENT] = parent;
    out.set(vec(`${at}.jointOffset`, d.jointOffset), o + BODY_DEF_JOINT_OFFSET);
    out[o + BODY_DEF_MASS] = num(`${at}.mass`, d.mass, true);
    out.set(vec(`${at}.com`, d.com), o + BODY_DEF_COM);
    out.set(vec(`${at}.inertia`, d.inertia, true), o + BODY_DEF_INERTIA);
    const s = d.shape;
    if (s?.kind === 'capsule') {
      out[o + BODY_DEF_SHAPE] = 0;
      out.set(vec(`${at}.shape.center`, s.center), o + BODY_DEF_SHAPE_CENTER);
      const axis = s.axis === 'x' ? 0 : s.axis === 'y' ? 1 : s.axis === 'z' ? 2 : fail(`${at}.shape.axis`, "'x', 'y' or 'z'", s.axis);
      out[o + BODY_DEF_SHAPE_A] = axis;
      out[o + BODY_DEF_SHAPE_B] = num(`${at}.shape.radius`, s.radius, true);
      out[o + BODY_DEF_SHAPE_C] = num(`${at}.shape.halfLength`, s.halfLength, false, true);
    } else if (s?.kind === 'box') {
      out[o + BODY_DEF_SHAPE] = 1;
      out.set(vec(`${at}.shape.center`, s.center), o + BODY_DEF_SHAPE_CENTER);
      out.set(vec(`${at}.shape.halfExtents`, s.halfExtents, true), o + BODY_DEF_SHAPE_A);
    } else {
      fail(`${at}.shape.kind`, "'capsule' or 'box'", (s as { kind?: unknown } | undefined)?.kind);
    }
    out[o + BODY_DEF_FLAGS] = supportBodies.includes(b) ? BODY_FLAG_SUPPORT : 0;
  }
  for (const s of supportBodies) {
    if (!(Number.isInteger(s) && s >= 0 && s < bodies.length)) fail('supportBodies', `body indices 0 to ${bodies.length - 1}`, s);
  }
  return out;
}
