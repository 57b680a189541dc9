import { afterEach, describe, expect, it } from 'vitest';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import { JOINT_COUNT, POSE_JOINT_ROT, POSE_STRIDE, VEL_STRIDE } from '../../src/core/character/layout.ts';
import { quatAngleBetween, quatFromAxisAngle } from '../../src/core/motion/quat.ts';
import { targetVelocities } from '../../src/core/response/passes.ts';
import type { World } from '../../src/core/physics/index.ts';
import { physics } from './load.ts';
import { bentPose, restPose } from './scene.ts';

let world: World | null = null;
afterEach(() => {
  world?.free();
  world = null;
});

/** Largest angle (rad) between each joint's rotation in `pose` and in `target`. */
function worstJointError(pose: Float64Array, target: Float64Array): number {
  let worst = 0;
  for (let j = 0; j < JOINT_COUNT; j++) {
    worst = Math.max(worst, quatAngleBetween(pose, POSE_JOINT_ROT + 4 * j, target, POSE_JOINT_ROT + 4 * j));
  }
  return worst;
}

describe('the inertia-scaled PD servo', () => {
  it('root held fixed, drives every joint from rest to a bent posture and holds it against gravity', async () => {
    const p = await physics();
    world = p.createWorld({ ground: false });
    // Static sag is about g / (kp d) for a body whose COM is d from its pivot (the hand: 8 cm).
    const c = world.addCharacter(HUMANOID, { kp: 4000, kv: 120, rootFixed: true });
    const start = restPose(1.2);
    const target = bentPose(1.2);
    c.setState(start);
    c.setTargets(target, POSE_JOINT_ROT);
    const pose = new Float64Array(POSE_STRIDE), vel = new Float64Array(VEL_STRIDE);
    expect(worstJointError(start, target)).toBeGreaterThan(0.5);
    world.step(2000); // 1 s to get there and settle
    c.readState(pose);
    const reached = worstJointError(pose, target);
    let drift = 0, speed = 0;
    for (let k = 0; k < 10; k++) {
      world.step(200); // then 1 s of holding
      c.readState(pose, vel);
      drift = Math.max(drift, worstJointError(pose, target));
      for (let i = 6; i < VEL_STRIDE; i++) speed = Math.max(speed, Math.abs(vel[i]!));
    }
    expect(reached).toBeLessThan(0.06);
    expect(drift).toBeLessThan(0.06);
    expect(speed).toBeLessThan(0.01);
    expect(Math.abs(pose[1]! - 1.2)).toBeLessThan(1e-12); // the root did not move
    // The torques it reads back hold the limbs up: the shoulders carry the arms' weight.
    const tq = new Float64Array(3 * JOINT_COUNT);
    c.readTorques(tq);
    const shoulder = Math.hypot(tq[9]!, tq[10]!, tq[11]!);
    expect(shoulder).toBeGreaterThan(2);
    expect(shoulder).toBeLessThan(50);
  });

  it('a passive character, root fixed, does not hold the posture (the servo did the work)', async () => {
    const p = await physics();
    world = p.createWorld({ ground: false });
    const c = world.addCharacter(HUMANOID, { passive: true, rootFixed: true });
    const target = bentPose(1.2);
    c.setState(target);
    c.setTargets(target, POSE_JOINT_ROT);
    world.step(1000);
    const pose = new Float64Array(POSE_STRIDE);
    c.readState(pose);
    expect(worstJointError(pose, target)).toBeGreaterThan(0.3);
    const tq = new Float64Array(3 * JOINT_COUNT);
    c.readTorques(tq);
    expect(tq.every((v) => v === 0)).toBe(true);
  });

  it('per-joint gain scales: a zero scale leaves that joint limp, the others hold', async () => {
    const p = await physics();
    world = p.createWorld({ ground: false });
    const c = world.addCharacter(HUMANOID, { kp: 4000, kv: 120, rootFixed: true });
    const target = bentPose(1.2);
    c.setState(target);
    c.setTargets(target, POSE_JOINT_ROT);
    const scales = new Float64Array(JOINT_COUNT).fill(1);
    scales[3] = 0; // right shoulder
    c.setGainScales(scales);
    world.step(1000);
    const pose = new Float64Array(POSE_STRIDE);
    c.readState(pose);
    const err = (j: number) => quatAngleBetween(pose, POSE_JOINT_ROT + 4 * j, target, POSE_JOINT_ROT + 4 * j);
    expect(err(3)).toBeGreaterThan(0.3);
    expect(err(6)).toBeLessThan(0.06); // left shoulder held
  });

  it('stays stable at gains far past the explicit limit (the servo is integrated implicitly)', async () => {
    const p = await physics();
    world = p.createWorld({ ground: false, gravity: [0, 0, 0] });
    const c = world.addCharacter(HUMANOID, { kp: 1e6, kv: 2e3, rootFixed: true });
    c.setState(restPose(1.2));
    c.setTargets(bentPose(1.2), POSE_JOINT_ROT);
    const r = world.step(400);
    expect(r.ok).toBe(true);
    const pose = new Float64Array(POSE_STRIDE);
    c.readState(pose);
    expect(worstJointError(pose, bentPose(1.2))).toBeLessThan(0.01);
  });

  it('the root servo tracks a moving, turning target and leaves the joints to the joint servo', async () => {
    const p = await physics();
    world = p.createWorld({ ground: false });
    const c = world.addCharacter(HUMANOID, { kp: 1000, kv: 60 });
    const pose = bentPose(1);
    c.setState(pose);
    c.setTargets(pose, POSE_JOINT_ROT);
    // Target: moving along +X at 1 m/s while turning about +Y at 1 rad/s.
    const target = new Float64Array(13);
    target.set([0, 1, 0, 0, 0, 0, 1, 1, 0, 0, 0, 1, 0]);
    c.setRootTarget(target, 25, 1);
    world.step(2000); // 1 s, one call: the target moves on by itself
    const out = new Float64Array(POSE_STRIDE);
    c.readState(out);
    // Gravity sags the root by about g / omega^2 = 1.6 cm.
    expect(Math.abs(out[0]! - 1)).toBeLessThan(0.01);
    expect(Math.abs(out[1]! - 1)).toBeLessThan(0.03);
    const yaw = new Float64Array([0, Math.sin(0.5), 0, Math.cos(0.5)]);
    expect(quatAngleBetween(out, 3, yaw, 0)).toBeLessThan(0.05);
    expect(worstJointError(out, pose)).toBeLessThan(0.1);
    // Off: the character falls.
    c.clearRootTarget();
    world.step(400);
    c.readState(out);
    expect(out[1]!).toBeLessThan(0.8);
    expect(() => c.setRootTarget(target, -1)).toThrow(/omega: expected a finite number >= 0 rad\/s, got -1/);
  });
  it('target velocities: a joint following a turning target keeps up with it, where the PD alone lags', async () => {
    const p = await physics();
    // The right shoulder (joint 3) turns at 6 rad/s for 0.3 s, its targets set every 1/120 s.
    const rate = 120, omega = 6, ticks = 36, J = 3;
    const targets = new Float32Array((ticks + 1) * 4 * JOINT_COUNT);
    for (let i = 0; i <= ticks; i++) {
      for (let j = 0; j < JOINT_COUNT; j++) targets[(i * JOINT_COUNT + j) * 4 + 3] = 1;
      quatFromAxisAngle(1, 0, 0, (omega * i) / rate, targets, (i * JOINT_COUNT + J) * 4);
    }
    const velocities = targetVelocities(targets);
    // The step from one target to the next, as an angular velocity: 6 rad/s about x, child frame.
    expect(velocities[J * 3]!).toBeCloseTo(omega, 6);
    expect(Math.hypot(velocities[J * 3 + 1]!, velocities[J * 3 + 2]!)).toBeLessThan(1e-6);
    const lag = (feedForward: boolean) => {
      world?.free();
      world = p.createWorld({ ground: false, gravity: [0, 0, 0] });
      // The attacker's gains (options.ts attackerKp, attackerKv).
      const c = world.addCharacter(HUMANOID, { kp: 1500, kv: 80, rootFixed: true });
      c.setState(restPose(1.2));
      const pose = new Float64Array(POSE_STRIDE);
      for (let i = 0; i < ticks; i++) {
        c.setTargets(targets, i * 4 * JOINT_COUNT);
        if (feedForward) c.setTargetVelocities(velocities, i * 3 * JOINT_COUNT);
        world.step(17);
      }
      c.readState(pose);
      // Behind the target it was last given, which is where it should be by now.
      return quatAngleBetween(pose, POSE_JOINT_ROT + 4 * J, targets, ((ticks - 1) * JOINT_COUNT + J) * 4);
    };
    const without = lag(false), withVel = lag(true);
    // The PD alone trails by about (kv + dt kp) / kp * omega = 0.32 rad.
    expect(without).toBeGreaterThan(0.2);
    expect(withVel).toBeLessThan(0.2 * without);
    const c = world!.addCharacter(HUMANOID, {});
    expect(() => c.setTargetVelocities(new Float64Array(3 * JOINT_COUNT).fill(Number.NaN))).toThrow(/velocities/);
  });
});
