import { describe, expect, it } from 'vitest';
import { HUMANOID, TOTAL_MASS, HUMANOID_STANDING_ROOT_HEIGHT } from '../../src/core/character/humanoid.ts';
import { BODY_COUNT, BODY_FRAME_STRIDE, BODY_PARENT, POSE_STRIDE } from '../../src/core/character/layout.ts';
import { shapeInertia } from '../../src/core/character/mass.ts';
import { centreOfMass, computeBodyTransforms } from '../../src/core/motion/fk.ts';

const EPS = 1e-5;

/** Slow, obvious FK with 3x3 matrices, to check the fast one. */
function matFromQuat(x: number, y: number, z: number, w: number): number[] {
  return [
    1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
    2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
    2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y),
  ];
}
function matMul(a: number[], b: number[]): number[] {
  const r = new Array<number>(9).fill(0);
  for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) for (let k = 0; k < 3; k++) r[3 * i + j]! += a[3 * i + k]! * b[3 * k + j]!;
  return r;
}
function matVec(a: number[], v: number[]): number[] {
  return [0, 1, 2].map((i) => a[3 * i]! * v[0]! + a[3 * i + 1]! * v[1]! + a[3 * i + 2]! * v[2]!);
}

function seeded(seed: number): () => number {
  let s = seed >>> 0;
  return () => ((s = (Math.imul(s, 1664525) + 1013904223) >>> 0) / 4294967296);
}

function randomPose(rand: () => number): Float32Array {
  const p = new Float32Array(POSE_STRIDE);
  p[0] = rand() - 0.5; p[1] = 0.9; p[2] = rand() - 0.5;
  for (let q = 3; q < POSE_STRIDE; q += 4) {
    let x = rand() - 0.5, y = rand() - 0.5, z = rand() - 0.5, w = rand() - 0.5;
    const n = Math.hypot(x, y, z, w); x /= n; y /= n; z /= n; w /= n;
    p[q] = x; p[q + 1] = y; p[q + 2] = z; p[q + 3] = w;
  }
  return p;
}

describe('HUMANOID', () => {
  it('has 16 bodies in layout order with positive masses summing to the adult total', () => {
    expect(HUMANOID.bodies.length).toBe(BODY_COUNT);
    let sum = 0;
    HUMANOID.bodies.forEach((b, i) => {
      expect(b.parent).toBe(BODY_PARENT[i]);
      expect(b.mass).toBeGreaterThan(0);
      for (const m of b.inertia) expect(m).toBeGreaterThan(0);
      sum += b.mass;
    });
    expect(sum).toBeCloseTo(TOTAL_MASS, 9);
    expect(HUMANOID.totalMass).toBeCloseTo(TOTAL_MASS, 9);
  });

  it('is left-right symmetric under MIRROR_BODY with the left side toward +X', () => {
    const pairs = [[4, 7], [5, 8], [6, 9], [10, 13], [11, 14], [12, 15]] as const;
    for (const [r, l] of pairs) {
      const R = HUMANOID.bodies[r]!, L = HUMANOID.bodies[l]!;
      expect(L.jointOffset[0]).toBeCloseTo(-R.jointOffset[0], 12);
      expect(L.jointOffset[1]).toBeCloseTo(R.jointOffset[1], 12);
      expect(L.mass).toBeCloseTo(R.mass, 12);
    }
    expect(HUMANOID.bodies[13]!.jointOffset[0]).toBeGreaterThan(0); // left hip at +X
    expect(HUMANOID.bodies[7]!.jointOffset[0]).toBeGreaterThan(0); // left shoulder at +X
  });

  it('has capsule inertia between the solid cylinder and box bounds', () => {
    // A capsule of radius r along y: its axial moment lies between that of a solid cylinder of the
    // same mass and radius (m r^2 / 2) and a sphere's (2/5 m r^2).
    const shape = { kind: 'capsule' as const, center: [0, 0, 0] as [number, number, number], axis: 'y' as const, radius: 0.1, halfLength: 0.2 };
    const I = shapeInertia(shape, 1);
    expect(I[1]).toBeLessThan(0.5 * 0.01);
    expect(I[1]).toBeGreaterThan(0.4 * 0.01);
    // Across: more than a thin rod of the cylinder's length, less than a rod of the full length.
    expect(I[0]).toBeGreaterThan((0.4 * 0.4) / 12);
    expect(I[0]).toBeLessThan((0.6 * 0.6) / 12 + 0.01);
    expect(I[0]).toBe(I[2]);
  });

  it('stands about 1.6 m tall with the standing root near DeepMimic\'s 0.88 m', () => {
    expect(HUMANOID_STANDING_ROOT_HEIGHT).toBeGreaterThan(0.85);
    expect(HUMANOID_STANDING_ROOT_HEIGHT).toBeLessThan(0.92);
  });
});

describe('HUMANOID shapes at rest', () => {
  // Rest pose: every body frame aligned with the world; body origins by summing joint offsets.
  const origin: number[][] = [];
  HUMANOID.bodies.forEach((b, i) => {
    const p = i === 0 ? [0, 0, 0] : origin[b.parent]!;
    origin.push([p[0]! + b.jointOffset[0], p[1]! + b.jointOffset[1], p[2]! + b.jointOffset[2]]);
  });
  /** Points filling a shape (world, rest pose) and the radius each stands for. */
  function fill(b: number): { pts: number[][]; r: number } {
    const s = HUMANOID.bodies[b]!.shape;
    const c = [0, 1, 2].map((k) => origin[b]![k]! + s.center[k]!);
    const pts: number[][] = [];
    if (s.kind === 'capsule') {
      const ax = { x: 0, y: 1, z: 2 }[s.axis];
      for (let i = 0; i <= 20; i++) {
        const p = c.slice();
        p[ax] = c[ax]! + s.halfLength * (2 * (i / 20) - 1);
        pts.push(p);
      }
      return { pts, r: s.radius };
    }
    for (let i = 0; i <= 6; i++) for (let j = 0; j <= 6; j++) for (let k = 0; k <= 6; k++) {
      pts.push([c[0]! + s.halfExtents[0] * (i / 3 - 1), c[1]! + s.halfExtents[1] * (j / 3 - 1), c[2]! + s.halfExtents[2] * (k / 3 - 1)]);
    }
    return { pts, r: 0 };
  }

  it('no two bodies that are not parent and child overlap', () => {
    for (let a = 0; a < BODY_COUNT; a++) {
      for (let b = a + 1; b < BODY_COUNT; b++) {
        if (BODY_PARENT[b] === a || BODY_PARENT[a] === b) continue;
        const A = fill(a), B = fill(b);
        let d = Infinity;
        for (const p of A.pts) for (const q of B.pts) d = Math.min(d, Math.hypot(p[0]! - q[0]!, p[1]! - q[1]!, p[2]! - q[2]!));
        expect(d - A.r - B.r, `${HUMANOID.bodies[a]!.name} / ${HUMANOID.bodies[b]!.name}`).toBeGreaterThan(0);
      }
    }
  });

  it('each shape reaches its child joint region, so the body looks connected', () => {
    for (let b = 1; b < BODY_COUNT; b++) {
      const p = HUMANOID.bodies[b]!.parent;
      const A = fill(p);
      let d = Infinity;
      for (const q of A.pts) d = Math.min(d, Math.hypot(q[0]! - origin[b]![0]!, q[1]! - origin[b]![1]!, q[2]! - origin[b]![2]!));
      expect(d - A.r, `${HUMANOID.bodies[p]!.name} to joint of ${HUMANOID.bodies[b]!.name}`).toBeLessThan(0.08);
    }
  });
});

describe('computeBodyTransforms', () => {
  it('matches a slow matrix FK on random poses', () => {
    const rand = seeded(7);
    const frames = 5;
    const poses = new Float32Array(frames * POSE_STRIDE);
    for (let f = 0; f < frames; f++) poses.set(randomPose(rand), f * POSE_STRIDE);
    const out = new Float32Array(frames * BODY_FRAME_STRIDE);
    computeBodyTransforms(HUMANOID, poses, frames, out);
    for (let f = 0; f < frames; f++) {
      const p = f * POSE_STRIDE;
      const R: number[][] = [];
      const P: number[][] = [];
      for (let b = 0; b < BODY_COUNT; b++) {
        if (b === 0) {
          R.push(matFromQuat(poses[p + 3]!, poses[p + 4]!, poses[p + 5]!, poses[p + 6]!));
          P.push([poses[p]!, poses[p + 1]!, poses[p + 2]!]);
        } else {
          const j = p + 7 + 4 * (b - 1);
          const pr = BODY_PARENT[b]!;
          R.push(matMul(R[pr]!, matFromQuat(poses[j]!, poses[j + 1]!, poses[j + 2]!, poses[j + 3]!)));
          const d = matVec(R[pr]!, HUMANOID.bodies[b]!.jointOffset);
          P.push([P[pr]![0]! + d[0]!, P[pr]![1]! + d[1]!, P[pr]![2]! + d[2]!]);
        }
        const o = f * BODY_FRAME_STRIDE + 7 * b;
        for (let k = 0; k < 3; k++) expect(Math.abs(out[o + k]! - P[b]![k]!)).toBeLessThan(EPS);
        const M = matFromQuat(out[o + 3]!, out[o + 4]!, out[o + 5]!, out[o + 6]!);
        for (let k = 0; k < 9; k++) expect(Math.abs(M[k]! - R[b]![k]!)).toBeLessThan(EPS);
      }
    }
  });

  it('puts the rest-pose centre of mass on the sagittal plane, above the hips, below the chest', () => {
    const pose = new Float32Array(POSE_STRIDE);
    for (let q = 3; q < POSE_STRIDE; q += 4) pose[q + 3] = 1;
    pose[1] = 1;
    const bodies = new Float32Array(BODY_FRAME_STRIDE);
    computeBodyTransforms(HUMANOID, pose, 1, bodies);
    const com = [0, 0, 0];
    centreOfMass(HUMANOID, bodies, com);
    expect(Math.abs(com[0]!)).toBeLessThan(1e-6);
    expect(com[1]!).toBeGreaterThan(1);
    expect(com[1]!).toBeLessThan(1 + HUMANOID.bodies[1]!.jointOffset[1] + 0.08);
    // Feet forward and shoulders slightly back nearly cancel: the COM stays within 2 cm of the root.
    expect(Math.abs(com[2]!)).toBeLessThan(0.02);
  });

  it('refuses arrays that are too short, naming the sizes', () => {
    expect(() => computeBodyTransforms(HUMANOID, new Float32Array(POSE_STRIDE), 2, new Float32Array(2 * BODY_FRAME_STRIDE))).toThrow(
      /Burst\.FK: poses hold 67 floats, need 134/,
    );
  });
});
