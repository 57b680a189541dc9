import { afterEach, describe, expect, it } from 'vitest';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import { BODY_FRAME_STRIDE, POSE_STRIDE, VEL_STRIDE } from '../../src/core/character/layout.ts';
import { computeBodyTransforms } from '../../src/core/motion/fk.ts';
import type { World } from '../../src/core/physics/index.ts';
import { physics } from './load.ts';
import { bentPose, momentum, tumblingVelocity } from './scene.ts';

let world: World | null = null;
afterEach(() => {
  world?.free();
  world = null;
});

function rel(a: number[], b: number[]): number {
  const d = Math.hypot(a[0]! - b[0]!, a[1]! - b[1]!, a[2]! - b[2]!);
  return d / Math.max(Math.hypot(b[0]!, b[1]!, b[2]!), 1e-9);
}

describe('character state', () => {
  it('reads back the pose and velocity it was given, and body transforms equal the kinematic FK', async () => {
    const p = await physics();
    world = p.createWorld({ ground: false, gravity: [0, 0, 0] });
    const c = world.addCharacter(HUMANOID);
    const pose = bentPose(1.1);
    const vel = tumblingVelocity();
    c.setState(pose, vel);
    const pose2 = new Float64Array(POSE_STRIDE), vel2 = new Float64Array(VEL_STRIDE);
    c.readState(pose2, vel2);
    for (let i = 0; i < POSE_STRIDE; i++) expect(Math.abs(pose2[i]! - pose[i]!)).toBeLessThan(1e-12);
    for (let i = 0; i < VEL_STRIDE; i++) expect(Math.abs(vel2[i]! - vel[i]!)).toBeLessThan(1e-12);
    const fk = new Float64Array(BODY_FRAME_STRIDE), got = new Float64Array(BODY_FRAME_STRIDE);
    computeBodyTransforms(HUMANOID, pose, 1, fk);
    c.readBodies(got);
    for (let i = 0; i < BODY_FRAME_STRIDE; i++) expect(Math.abs(got[i]! - fk[i]!)).toBeLessThan(1e-12);
  });

  it('falls under gravity at g when nothing else acts', async () => {
    const p = await physics();
    world = p.createWorld({ ground: false, gravity: [0, -9.81, 0] });
    const c = world.addCharacter(HUMANOID, { passive: true });
    const pose = bentPose(5);
    c.setState(pose);
    const before = momentum(HUMANOID, pose, new Float64Array(VEL_STRIDE));
    world.step(1000); // 0.5 s
    const pose2 = new Float64Array(POSE_STRIDE), vel2 = new Float64Array(VEL_STRIDE);
    c.readState(pose2, vel2);
    const after = momentum(HUMANOID, pose2, vel2);
    const m = HUMANOID.totalMass;
    expect(before.lin[1]).toBe(0);
    expect(Math.abs(after.lin[1]! / m - -9.81 * 0.5)).toBeLessThan(1e-9);
    expect(Math.abs(after.lin[0]!) + Math.abs(after.lin[2]!)).toBeLessThan(1e-9);
  });
});

describe('free flight without gravity', () => {
  for (const passive of [true, false]) {
    it(`conserves linear and angular momentum of a tumbling character over 1 s (${passive ? 'passive' : 'PD on'})`, async () => {
      const p = await physics();
      world = p.createWorld({ ground: false, gravity: [0, 0, 0] });
      const c = world.addCharacter(HUMANOID, { passive });
      const pose = bentPose(3);
      const vel = tumblingVelocity();
      c.setState(pose, vel);
      // Targets away from the pose: the servo works hard, but its torques are internal.
      c.setTargets(bentPose(0).map((v, i) => (i >= 7 && i % 4 === 2 ? v + 0.3 : v)), 7);
      const start = momentum(HUMANOID, pose, vel);
      const pose2 = new Float64Array(POSE_STRIDE), vel2 = new Float64Array(VEL_STRIDE);
      let worst = 0;
      for (let k = 0; k < 20; k++) {
        expect(world.step(100).ok).toBe(true);
        c.readState(pose2, vel2);
        const now = momentum(HUMANOID, pose2, vel2);
        worst = Math.max(worst, rel(now.lin, start.lin), rel(now.ang, start.ang));
      }
      expect(world.time).toBeCloseTo(1, 12);
      expect(worst).toBeLessThan(1e-4);
      // The body really moved (the test would be empty otherwise).
      let moved = 0;
      for (let i = 7; i < POSE_STRIDE; i++) moved = Math.max(moved, Math.abs(pose2[i]! - pose[i]!));
      expect(moved).toBeGreaterThan(0.02);
    });
  }

  it('converges with the step: 0.25 s of tumbling at dt and at dt / 4 agree within 2 mm', async () => {
    const p = await physics();
    const run = (dt: number) => {
      const w = p.createWorld({ ground: false, gravity: [0, 0, 0], dt });
      try {
        const c = w.addCharacter(HUMANOID, { passive: true });
        c.setState(bentPose(2), tumblingVelocity());
        expect(w.step(Math.round(0.25 / dt)).ok).toBe(true);
        const out = new Float64Array(BODY_FRAME_STRIDE);
        c.readBodies(out);
        return out;
      } finally {
        w.free();
      }
    };
    const coarse = run(0.0005), fine = run(0.000125), start = new Float64Array(BODY_FRAME_STRIDE);
    computeBodyTransforms(HUMANOID, bentPose(2), 1, start);
    let diff = 0, travel = 0;
    for (let b = 0; b < 16; b++) {
      const o = 7 * b;
      diff = Math.max(diff, Math.hypot(coarse[o]! - fine[o]!, coarse[o + 1]! - fine[o + 1]!, coarse[o + 2]! - fine[o + 2]!));
      travel = Math.max(travel, Math.hypot(coarse[o]! - start[o]!, coarse[o + 1]! - start[o + 1]!, coarse[o + 2]! - start[o + 2]!));
    }
    expect(travel).toBeGreaterThan(0.2);
    expect(diff).toBeLessThan(0.002);
  });

  it('an impulse at a point changes linear momentum by the impulse and angular momentum by r x J', async () => {
    const p = await physics();
    world = p.createWorld({ ground: false, gravity: [0, 0, 0] });
    const c = world.addCharacter(HUMANOID, { passive: true });
    const pose = bentPose(2);
    c.setState(pose);
    const bodies = new Float64Array(BODY_FRAME_STRIDE);
    c.readBodies(bodies);
    const point = [bodies[7 * 2]! + 0.05, bodies[7 * 2 + 1]! + 0.1, bodies[7 * 2 + 2]! + 0.08];
    const J = [3, -2, 25];
    c.applyImpulse(2, point, J);
    world.step(1);
    const pose2 = new Float64Array(POSE_STRIDE), vel2 = new Float64Array(VEL_STRIDE);
    c.readState(pose2, vel2);
    const m = momentum(HUMANOID, pose2, vel2);
    for (let k = 0; k < 3; k++) expect(Math.abs(m.lin[k]! - J[k]!)).toBeLessThan(1e-9);
    const rxJ = [point[1]! * J[2]! - point[2]! * J[1]!, point[2]! * J[0]! - point[0]! * J[2]!, point[0]! * J[1]! - point[1]! * J[0]!];
    // One substep of motion moves the bodies a little: angular momentum about the origin is still exact.
    for (let k = 0; k < 3; k++) expect(Math.abs(m.ang[k]! - rxJ[k]!)).toBeLessThan(1e-6 * Math.hypot(...rxJ));
    // The impulse is used once: the next step keeps the momentum.
    world.step(10);
    c.readState(pose2, vel2);
    const m2 = momentum(HUMANOID, pose2, vel2);
    expect(rel(m2.lin, m.lin)).toBeLessThan(1e-9);
  });

  it('a force applies for the substeps of one step call, then stops', async () => {
    const p = await physics();
    world = p.createWorld({ ground: false, gravity: [0, 0, 0] });
    const c = world.addCharacter(HUMANOID, { passive: true });
    c.setState(bentPose(2));
    const bodies = new Float64Array(BODY_FRAME_STRIDE);
    c.readBodies(bodies);
    c.applyForce(12, [bodies[7 * 12]!, bodies[7 * 12 + 1]!, bodies[7 * 12 + 2]!], [0, 0, 100]);
    world.step(20);
    world.step(20);
    const pose2 = new Float64Array(POSE_STRIDE), vel2 = new Float64Array(VEL_STRIDE);
    c.readState(pose2, vel2);
    const m = momentum(HUMANOID, pose2, vel2);
    expect(Math.abs(m.lin[2]! - 100 * 20 * world.dt)).toBeLessThan(1e-9);
  });
});
