/**
 * The pure parts of the game-step bench (bench/game-step.bench.ts): HUMANOID's bodies as another
 * engine's rigid bodies take them, a game loop's substep schedule, and the standing criterion.
 * No engine is loaded here, so tests/unit can check these without Havok or the wasm.
 * Metres, seconds, kilograms; Y up; quaternions (x, y, z, w).
 */
import type { BodyDefinition, CharacterDefinition, Vec3 } from '../src/core/character/types.ts';

/** A body's collision shape in its body frame, as Havok's HP_Shape_CreateCapsule / CreateBox take it. */
export type RigidShape =
  | { kind: 'capsule'; pointA: Vec3; pointB: Vec3; radius: number }
  /** extents: the full edge lengths (twice the half-extents), as HP_Shape_CreateBox takes them. */
  | { kind: 'box'; center: Vec3; extents: Vec3 };

/** One free rigid body of a character: its shape and mass in its body frame. */
export interface RigidBody {
  shape: RigidShape;
  /** HP_Body_SetMassProperties's tuple: centre of mass, mass, inertia per kg (kg m^2 / kg), its rotation. */
  massProperties: [Vec3, number, Vec3, [number, number, number, number]];
  /** The body frame's origin in the world, rest pose, the root at `rootHeight` above the origin. */
  restPosition: Vec3;
}

/** A body's shape as the ends of a capsule's segment, or a box's centre and full edge lengths. */
export function rigidShape(body: BodyDefinition): RigidShape {
  const s = body.shape;
  if (s.kind === 'box') {
    return { kind: 'box', center: [s.center[0], s.center[1], s.center[2]], extents: [2 * s.halfExtents[0], 2 * s.halfExtents[1], 2 * s.halfExtents[2]] };
  }
  const k = s.axis === 'x' ? 0 : s.axis === 'y' ? 1 : 2;
  const a: Vec3 = [s.center[0], s.center[1], s.center[2]];
  const b: Vec3 = [s.center[0], s.center[1], s.center[2]];
  a[k] -= s.halfLength;
  b[k] += s.halfLength;
  return { kind: 'capsule', pointA: a, pointB: b, radius: s.radius };
}

/**
 * Every body of `def` as a free rigid body: the same shapes, masses, centres of mass and principal
 * inertias (along the body axes, so no inertia rotation), placed in the rest pose (every joint the
 * identity, so every body frame is aligned with the world) with the root at `rootHeight`.
 */
export function rigidBodies(def: CharacterDefinition, rootHeight: number): RigidBody[] {
  const pos: Vec3[] = [];
  return def.bodies.map((body, b) => {
    const p = body.parent;
    const o = body.jointOffset;
    pos[b] = p < 0 ? [0, rootHeight, 0] : [pos[p]![0] + o[0], pos[p]![1] + o[1], pos[p]![2] + o[2]];
    const m = body.mass;
    return {
      shape: rigidShape(body),
      massProperties: [[body.com[0], body.com[1], body.com[2]], m, [body.inertia[0] / m, body.inertia[1] / m, body.inertia[2] / m], [0, 0, 0, 1]],
      restPosition: pos[b]!,
    };
  });
}

/**
 * How many fixed substeps of `dt` a game loop takes in each of `frames` frames of `frameDt`: it adds
 * frameDt to what is left over and steps while a whole substep fits (1e-9 s of slack, so that 1/60
 * over 1/240 is 4, not 3). The counts average frameDt / dt; their sum is the floor of
 * frames * frameDt / dt (within the slack).
 */
export function substepSchedule(frameDt: number, dt: number, frames: number): Int32Array {
  const out = new Int32Array(frames);
  let left = 0;
  for (let f = 0; f < frames; f++) {
    left += frameDt;
    const n = Math.floor((left + 1e-9) / dt);
    out[f] = n;
    left -= n * dt;
  }
  return out;
}

/**
 * The standing criterion: the pelvis's height, sampled once a frame, never further than `tolerance`
 * (m) from `start`, and every sample finite. Returns the largest deviation (Infinity if a sample is
 * not finite), the first sample outside the tolerance (-1 if none) and whether it stood.
 */
export function standingCheck(
  heights: ArrayLike<number>,
  start: number,
  tolerance: number,
): { maxDeviation: number; firstOutside: number; stands: boolean } {
  let worst = 0;
  let first = -1;
  for (let i = 0; i < heights.length; i++) {
    const d = Math.abs(heights[i]! - start);
    const outside = !(d <= tolerance);
    if (outside && first < 0) first = i;
    worst = Number.isFinite(d) ? Math.max(worst, d) : Infinity;
  }
  return { maxDeviation: worst, firstOutside: first, stands: first < 0 };
}

export function median(xs: readonly number[]): number {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.floor(s.length / 2)]!;
}

/**
 * The diagonal of the PD inertia Burst scales joint `b - 1`'s torque by (wasm/src/bw_character.cpp,
 * inertia 'subtree'): every body of body b's outboard subtree, its own inertia plus its mass at its
 * centre's rest-pose offset from b's pivot, about that pivot along the (rest-pose, world-aligned)
 * body axes, kg m^2. The off-diagonal terms (the centres' offsets across two axes) are left out.
 */
export function subtreeInertia(def: CharacterDefinition, b: number): Vec3 {
  const out: Vec3 = [0, 0, 0];
  for (let k = b; k < def.bodies.length; k++) {
    const off: Vec3 = [0, 0, 0];
    let j = k;
    while (j > b) {
      const o = def.bodies[j]!.jointOffset;
      off[0] += o[0];
      off[1] += o[1];
      off[2] += o[2];
      j = def.bodies[j]!.parent;
    }
    if (j !== b) continue;
    const body = def.bodies[k]!;
    const r: Vec3 = [off[0] + body.com[0], off[1] + body.com[1], off[2] + body.com[2]];
    const r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    for (let i = 0; i < 3; i++) out[i] += body.inertia[i]! + body.mass * (r2 - r[i]! * r[i]!);
  }
  return out;
}
