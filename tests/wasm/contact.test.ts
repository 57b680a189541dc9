import { afterEach, describe, expect, it } from 'vitest';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import { BODY_FRAME_STRIDE, POSE_STRIDE, SUPPORT_BODIES, VEL_STRIDE } from '../../src/core/character/layout.ts';
import {
  CONTACT_BODY_A,
  CONTACT_BODY_B,
  CONTACT_CHAR_A,
  CONTACT_CHAR_B,
  CONTACT_CHARACTER,
  CONTACT_GROUND,
  CONTACT_IMPULSE,
  CONTACT_KIND,
  CONTACT_NORMAL,
  CONTACT_NORMAL_IMPULSE,
  CONTACT_POINT,
  CONTACT_SELF,
  CONTACT_STRIDE,
  CONTACT_SUBSTEP,
  type World,
} from '../../src/core/physics/index.ts';
import { quatFromAxisAngle } from '../../src/core/motion/quat.ts';
import { physics } from './load.ts';
import { bodyMotion, lowestY, restPose, standingHeight } from './scene.ts';

let world: World | null = null;
afterEach(() => {
  world?.free();
  world = null;
});

function kinetic(pose: Float64Array, vel: Float64Array): number {
  const m = bodyMotion(HUMANOID, pose, vel);
  let e = 0;
  for (let b = 0; b < 16; b++) {
    const d = HUMANOID.bodies[b]!;
    e += 0.5 * d.mass * (m.v[3 * b]! ** 2 + m.v[3 * b + 1]! ** 2 + m.v[3 * b + 2]! ** 2);
  }
  return e;
}

describe('ground contact', () => {
  it('a passive character dropped from standing falls, comes to rest, and no body is ever 1 cm below the ground', async () => {
    const p = await physics();
    world = p.createWorld();
    const c = world.addCharacter(HUMANOID, { passive: true });
    c.setState(restPose(standingHeight(HUMANOID) + 0.001));
    const bodies = new Float64Array(BODY_FRAME_STRIDE);
    const pose = new Float64Array(POSE_STRIDE), vel = new Float64Array(VEL_STRIDE);
    let deepest = 0;
    let lateKinetic = 0;
    const substeps = 8000; // 4 s
    for (let s = 0; s < substeps; s++) {
      expect(world.step(1).ok).toBe(true);
      c.readBodies(bodies);
      for (let b = 0; b < 16; b++) deepest = Math.max(deepest, -lowestY(HUMANOID, bodies, b));
      if (s >= substeps - 1000 && s % 100 === 0) {
        c.readState(pose, vel);
        lateKinetic = Math.max(lateKinetic, kinetic(pose, vel));
      }
    }
    c.readState(pose, vel);
    expect(pose[1]).toBeLessThan(0.4); // it fell
    expect(deepest).toBeGreaterThan(0); // it touched
    expect(deepest).toBeLessThan(0.01);
    expect(lateKinetic).toBeLessThan(1e-3); // at rest over the last 0.5 s
  });

  it('feet carry the weight standing: ground impulse over 0.5 s equals m g t, only the feet touch', async () => {
    const p = await physics();
    world = p.createWorld();
    const c = world.addCharacter(HUMANOID, { kp: 1000, kv: 60 });
    const pose = restPose(standingHeight(HUMANOID) + 0.0005);
    c.setState(pose);
    c.setTargets(pose, 7);
    c.setGainScales(Array.from({ length: 15 }, (_, j) => (j === 11 || j === 14 ? 60 : 1))); // stiff ankles
    world.step(3000); // stand 1.5 s first: it does not topple
    let normal = 0;
    const touched = new Set<number>();
    for (let k = 0; k < 10; k++) {
      world.step(100);
      const ct = world.contacts;
      for (let i = 0; i < ct.length; i += CONTACT_STRIDE) {
        expect(ct[i + CONTACT_KIND]).toBe(CONTACT_GROUND);
        expect(ct[i + CONTACT_CHAR_A]).toBe(c.handle);
        expect(ct[i + CONTACT_BODY_B]).toBe(-1);
        expect(ct[i + CONTACT_NORMAL + 1]).toBe(1);
        expect(ct[i + CONTACT_SUBSTEP]).toBeLessThan(100);
        touched.add(ct[i + CONTACT_BODY_A]!);
        normal += ct[i + CONTACT_IMPULSE + 1]!;
      }
    }
    expect([...touched].sort()).toEqual([...SUPPORT_BODIES].sort());
    const weightImpulse = HUMANOID.totalMass * 9.81 * 0.5;
    expect(Math.abs(normal - weightImpulse) / weightImpulse).toBeLessThan(0.02);
    const out = new Float64Array(POSE_STRIDE);
    c.readState(out);
    expect(Math.abs(out[1]! - pose[1]!)).toBeLessThan(0.01); // still standing
  });

  it('friction holds a ragdoll on a 0.4 slope below its Coulomb limit and lets it slide above', async () => {
    const p = await physics();
    // A slope of tan(theta) = 0.4, as a tilted gravity: every body gets its share of the pull.
    const g = 9.81, slope = 0.4;
    const gravity: [number, number, number] = [(g * slope) / Math.hypot(1, slope), -g / Math.hypot(1, slope), 0];
    const slide = (friction: number) => {
      const w = p.createWorld({ friction });
      try {
        const c = w.addCharacter(HUMANOID, { passive: true });
        const pose = restPose(0.2); // lying on its back
        quatFromAxisAngle(1, 0, 0, -Math.PI / 2, pose, 3);
        c.setState(pose);
        w.step(1000); // lands with gravity straight down
        w.set({ gravity });
        w.step(2000); // the limbs settle into the new pull
        const b = new Float64Array(POSE_STRIDE);
        c.readState(b);
        w.step(1000);
        const d = new Float64Array(POSE_STRIDE);
        c.readState(d);
        return d[0]! - b[0]!; // down-slope travel over the last 0.5 s
      } finally {
        w.free();
      }
    };
    expect(Math.abs(slide(1.0))).toBeLessThan(0.002);
    expect(slide(0.2)).toBeGreaterThan(0.2);
  });
});

describe('character against character', () => {
  it('two characters collide: records name both, the normal is unit, impulses push them apart', async () => {
    const p = await physics();
    world = p.createWorld({ ground: false, gravity: [0, 0, 0] });
    const a = world.addCharacter(HUMANOID, { passive: true });
    const b = world.addCharacter(HUMANOID, { passive: true });
    // Face to face 0.6 m apart, closing at 2 m/s.
    const pa = restPose(1, 0, 0), pb = restPose(1, 0, 0.6);
    quatFromAxisAngle(0, 1, 0, Math.PI, pb, 3);
    const va = new Float64Array(VEL_STRIDE), vb = new Float64Array(VEL_STRIDE);
    va[2] = 1;
    vb[2] = -1;
    a.setState(pa, va);
    b.setState(pb, vb);
    let records = 0, impulseOnA = 0;
    for (let k = 0; k < 40; k++) {
      world.step(25);
      const ct = world.contacts;
      for (let i = 0; i < ct.length; i += CONTACT_STRIDE) {
        expect(ct[i + CONTACT_KIND]).toBe(CONTACT_CHARACTER);
        expect(ct[i + CONTACT_CHAR_A]).toBe(a.handle);
        expect(ct[i + CONTACT_CHAR_B]).toBe(b.handle);
        const n = [ct[i + CONTACT_NORMAL]!, ct[i + CONTACT_NORMAL + 1]!, ct[i + CONTACT_NORMAL + 2]!];
        expect(Math.abs(Math.hypot(...n) - 1)).toBeLessThan(1e-9);
        expect(ct[i + CONTACT_NORMAL_IMPULSE]).toBeGreaterThan(0);
        expect(ct[i + CONTACT_POINT + 2]).toBeGreaterThan(-0.2);
        expect(ct[i + CONTACT_POINT + 2]).toBeLessThan(0.8);
        impulseOnA += ct[i + CONTACT_IMPULSE + 2]!;
        records++;
      }
    }
    expect(records).toBeGreaterThan(10);
    expect(impulseOnA).toBeLessThan(-20); // A (moving +Z) is pushed back toward -Z
    const sa = new Float64Array(POSE_STRIDE), sva = new Float64Array(VEL_STRIDE);
    const sb = new Float64Array(POSE_STRIDE), svb = new Float64Array(VEL_STRIDE);
    a.readState(sa, sva);
    b.readState(sb, svb);
    expect(sa[2]! - sb[2]!).toBeLessThan(0); // they did not pass through each other
    // Momentum of the pair is conserved through the collision (equal and opposite forces).
    const bodiesA = bodyMotion(HUMANOID, sa, sva), bodiesB = bodyMotion(HUMANOID, sb, svb);
    let pz = 0;
    for (let k = 0; k < 16; k++) pz += HUMANOID.bodies[k]!.mass * (bodiesA.v[3 * k + 2]! + bodiesB.v[3 * k + 2]!);
    expect(Math.abs(pz)).toBeLessThan(1e-4); // of 2 x 62 kg m/s
    expect(sva[2]).toBeLessThan(0.9); // A was slowed
  });

  it('no contact is computed while the characters are apart', async () => {
    const p = await physics();
    world = p.createWorld({ ground: false, gravity: [0, 0, 0] });
    const a = world.addCharacter(HUMANOID, { passive: true });
    const b = world.addCharacter(HUMANOID, { passive: true });
    a.setState(restPose(1, 0, 0));
    b.setState(restPose(1, 0, 1.5));
    world.step(200);
    expect(world.contactCount).toBe(0);
  });

  it('self-collision, when on, pushes apart two non-adjacent bodies that cross (the thighs)', async () => {
    const p = await physics();
    const crossed = (selfCollision: boolean) => {
      const w = p.createWorld({ ground: false, gravity: [0, 0, 0] });
      try {
        const c = w.addCharacter(HUMANOID, { passive: true, selfCollision });
        const pose = restPose(1);
        quatFromAxisAngle(0, 0, 1, 0.45, pose, 7 + 4 * 9); // right hip: swing the thigh across the left one
        c.setState(pose);
        w.step(20);
        const ct = w.contacts;
        let pairs = 0, others = 0;
        for (let i = 0; i < ct.length; i += CONTACT_STRIDE) {
          if (ct[i + CONTACT_KIND] !== CONTACT_SELF) continue;
          expect(ct[i + CONTACT_CHAR_A]).toBe(c.handle);
          expect(ct[i + CONTACT_CHAR_B]).toBe(c.handle);
          const pair = [ct[i + CONTACT_BODY_A], ct[i + CONTACT_BODY_B]].sort().join('-');
          if (pair === '10-13' || pair === '11-14' || pair === '10-14' || pair === '11-13') pairs++;
          else others++;
        }
        return { pairs, others };
      } finally {
        w.free();
      }
    };
    const on = crossed(true), off = crossed(false);
    expect(on.pairs).toBeGreaterThan(0);
    expect(off.pairs + off.others).toBe(0);
  });
});
