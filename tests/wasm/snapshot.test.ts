import { afterEach, describe, expect, it } from 'vitest';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import { BODY_FRAME_STRIDE, POSE_JOINT_ROT, POSE_STRIDE, VEL_STRIDE } from '../../src/core/character/layout.ts';
import { quatFromAxisAngle } from '../../src/core/motion/quat.ts';
import { physicsFingerprint, type Physics, type World } from '../../src/core/physics/index.ts';
import { freshPhysics, physics } from './load.ts';
import { bentPose, restPose, standingHeight } from './scene.ts';

let worlds: World[] = [];
afterEach(() => {
  for (const w of worlds) w.free();
  worlds = [];
});

/** Two characters: a standing PD recipient and a passive attacker thrown at it, on the ground. */
function scene(p: Physics) {
  const w = p.createWorld({ friction: 0.8 });
  worlds.push(w);
  const a = w.addCharacter(HUMANOID, { kp: 800, kv: 50 });
  const b = w.addCharacter(HUMANOID, { passive: true });
  const pa = restPose(standingHeight(HUMANOID) + 0.001);
  a.setState(pa);
  a.setTargets(bentPose(0), POSE_JOINT_ROT);
  const pb = restPose(1.2, 0, 0.9);
  quatFromAxisAngle(0, 1, 0, Math.PI, pb, 3);
  const vb = new Float64Array(VEL_STRIDE);
  vb[2] = -3;
  vb[4] = 0.5;
  b.setState(pb, vb);
  b.applyImpulse(2, [0, 1.3, 0.9], [0, 0, -10]);
  return { w, a, b };
}

/** Every number of the world's state, as the bytes of a Float64Array. */
function stateOf(s: ReturnType<typeof scene>): Float64Array {
  const out = new Float64Array(2 * (POSE_STRIDE + VEL_STRIDE + BODY_FRAME_STRIDE));
  let o = 0;
  for (const c of [s.a, s.b]) {
    c.readState(out.subarray(o, o + POSE_STRIDE), out.subarray(o + POSE_STRIDE, o + POSE_STRIDE + VEL_STRIDE));
    o += POSE_STRIDE + VEL_STRIDE;
    c.readBodies(out, o);
    o += BODY_FRAME_STRIDE;
  }
  return out;
}

function bitsEqual(x: Float64Array, y: Float64Array): boolean {
  const a = new Uint32Array(x.buffer, x.byteOffset, x.length * 2), b = new Uint32Array(y.buffer, y.byteOffset, y.length * 2);
  return a.length === b.length && a.every((v, i) => v === b[i]);
}

describe('determinism', () => {
  it('snapshot, run, restore, run again: bit-identical states and contacts', async () => {
    const s = scene(await physics());
    s.w.step(600); // into the collision
    const t0 = s.w.time;
    const snap = s.w.snapshot();
    expect(snap.length).toBe(s.w.snapshotSize);
    s.w.step(900);
    const first = stateOf(s);
    const contacts1 = s.w.contacts.slice();
    const t1 = s.w.time;
    s.w.restore(snap);
    expect(s.w.time).toBe(t0);
    s.w.step(900);
    expect(bitsEqual(stateOf(s), first)).toBe(true);
    expect(bitsEqual(s.w.contacts.slice(), contacts1)).toBe(true);
    expect(s.w.time).toBe(t1);
    expect(contacts1.length).toBeGreaterThan(0);
  });

  it('two runs from one input are bit-identical, in one module and in a fresh one', async () => {
    const run = (p: Physics) => {
      const s = scene(p);
      s.w.step(1500);
      return stateOf(s);
    };
    const x = run(await physics());
    const y = run(await physics());
    const z = run(await freshPhysics());
    expect(bitsEqual(x, y)).toBe(true);
    expect(bitsEqual(x, z)).toBe(true);
  });

  it('the fingerprint scenario (for comparing Node with the page) is stable across module instances', async () => {
    const f1 = physicsFingerprint(await physics());
    const f2 = physicsFingerprint(await freshPhysics());
    expect(f1).toMatch(/^[0-9a-f]{16}$/);
    expect(f2).toBe(f1);
  });

  it('a changed input changes the result (the comparison is not vacuous)', async () => {
    const p = await physics();
    const s1 = scene(p);
    s1.w.step(300);
    const s2 = scene(p);
    s2.b.applyImpulse(2, [0, 1.3, 0.9], [0, 0, -1e-6]);
    s2.w.step(300);
    expect(bitsEqual(stateOf(s1), stateOf(s2))).toBe(false);
  });

  it('a restored snapshot from another world of the same shape gives the same run', async () => {
    const p = await physics();
    const s1 = scene(p), s2 = scene(p);
    s1.w.step(500);
    s2.w.restore(s1.w.snapshot());
    s1.w.step(200);
    s2.w.step(200);
    expect(bitsEqual(stateOf(s1), stateOf(s2))).toBe(true);
  });

  it('refuses a snapshot of a world with different characters', async () => {
    const p = await physics();
    const s = scene(p);
    const other = p.createWorld();
    worlds.push(other);
    other.addCharacter(HUMANOID);
    expect(() => s.w.restore(other.snapshot())).toThrow(/Burst\.Physics: World\.restore: .*(doubles|characters)/);
    const junk = new Float64Array(s.w.snapshotSize);
    expect(() => s.w.restore(junk)).toThrow(/not a snapshot/);
  });
});
