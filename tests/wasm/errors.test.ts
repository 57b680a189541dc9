import { describe, expect, it } from 'vitest';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import type { CharacterDefinition } from '../../src/core/character/types.ts';
import { POSE_STRIDE, VEL_STRIDE } from '../../src/core/character/layout.ts';
import { BODY_DEF_MASS, BODY_DEF_PARENT, BODY_DEF_STRIDE, encodeDefinition, W } from '../../src/core/physics/index.ts';
import type { RawExports } from '../../src/core/physics/module.ts';
import { freshPhysics, physics, rawModule } from './load.ts';
import { restPose } from './scene.ts';

function edited(edit: (d: CharacterDefinition) => void): CharacterDefinition {
  const d = structuredClone(HUMANOID);
  edit(d);
  return d;
}

function lastError(raw: RawExports): string {
  const u8 = new Uint8Array(raw.memory.buffer);
  let s = '';
  for (let i = raw.bw_last_error(); u8[i] !== 0; i++) s += String.fromCharCode(u8[i]!);
  return s;
}

describe('bad input, in TypeScript', () => {
  it('a bad definition is refused naming the body, the field and the value', async () => {
    const p = await physics();
    const w = p.createWorld();
    try {
      expect(() => w.addCharacter(edited((d) => (d.bodies[3]!.mass = -1)))).toThrow(
        'Burst.Physics: addCharacter: bodies[3] (head).mass: expected a number > 0, got -1',
      );
      expect(() => w.addCharacter(edited((d) => (d.bodies[5]!.mass = 0)))).toThrow(/bodies\[5\] \(rightForearm\)\.mass: expected a number > 0, got 0/);
      expect(() => w.addCharacter(edited((d) => (d.bodies[2]!.com[1] = NaN)))).toThrow(/bodies\[2\] \(chest\)\.com\[1\]: expected a finite number, got NaN/);
      expect(() => w.addCharacter(edited((d) => (d.bodies[7]!.parent = 9)))).toThrow(/bodies\[7\] \(leftUpperArm\)\.parent: expected an earlier body index \(0 to 6\), got 9/);
      expect(() => w.addCharacter(edited((d) => (d.bodies[0]!.parent = 0)))).toThrow(/bodies\[0\] \(pelvis\)\.parent: expected -1/);
      expect(() => w.addCharacter(edited((d) => (d.bodies[4]!.inertia[2] = Infinity)))).toThrow(/inertia\[2\]: expected a finite number, got Infinity/);
      expect(() => w.addCharacter(edited((d) => (d.bodies[12]!.shape = { kind: 'box', center: [0, 0, 0], halfExtents: [0.1, -0.1, 0.1] })))).toThrow(
        /bodies\[12\] \(rightFoot\)\.shape\.halfExtents\[1\]: expected a number > 0, got -0\.1/,
      );
      // Nothing already built was lost: the world still works with a good character.
      expect(w.characters.length).toBe(0);
      const c = w.addCharacter(HUMANOID);
      c.setState(restPose(2));
      expect(w.step(10).ok).toBe(true);
    } finally {
      w.free();
    }
  });

  it('a time step outside (0, 0.05] and non-finite options are refused', async () => {
    const p = await physics();
    expect(() => p.createWorld({ dt: 0 })).toThrow('Burst.Physics: World.set: dt: expected a time step in (0, 0.05] s, got 0');
    expect(() => p.createWorld({ dt: 0.06 })).toThrow(/dt: expected a time step in \(0, 0\.05\] s, got 0\.06/);
    expect(() => p.createWorld({ dt: -1e-4 })).toThrow(/got -0\.0001/);
    expect(() => p.createWorld({ friction: NaN })).toThrow('Burst.Physics: World.set: friction: expected a finite number, got NaN');
    expect(() => p.createWorld({ gravity: [0, Infinity, 0] })).toThrow(/gravity\[1\]: expected a finite number, got Infinity/);
    const w = p.createWorld();
    try {
      expect(() => w.set({ dt: 1 })).toThrow(/dt/);
      expect(w.dt).toBe(0.0005); // unchanged
      const c = w.addCharacter(HUMANOID);
      const pose = restPose(1);
      pose[9] = NaN;
      expect(() => c.setState(pose)).toThrow('Burst.Physics: Character.setState: pose[9]: expected a finite number, got NaN');
      const vel = new Float64Array(VEL_STRIDE);
      vel[40] = -Infinity;
      expect(() => c.setState(restPose(1), vel)).toThrow(/velocity\[40\]: expected a finite number, got -Infinity/);
      expect(() => c.setState(new Float64Array(10))).toThrow(/pose holds 10 numbers, need 67/);
      expect(() => c.setTargets(new Float64Array(60))).toThrow(/quaternion 0 has length 0/);
      expect(() => c.set({ kp: -5 })).toThrow(/kp: expected >= 0, got -5/);
      expect(() => c.applyImpulse(16, [0, 0, 0], [1, 0, 0])).toThrow(/body: expected 0 to 15, got 16/);
      expect(() => w.step(1.5)).toThrow(/substeps: expected an integer/);
      const out = new Float64Array(POSE_STRIDE);
      c.readState(out); // the character survived all of that
      expect(out[1]).toBe(0);
    } finally {
      w.free();
    }
  });

  it('bytes that are not the module are refused', async () => {
    const { loadPhysics } = await import('../../src/core/physics/index.ts');
    await expect(loadPhysics(new Uint8Array([1, 2, 3, 4]))).rejects.toThrow(/Burst\.Physics: the bytes are not a wasm module/);
    await expect(loadPhysics('/nonexistent/burst_physics.wasm')).rejects.toThrow(/Burst\.Physics: cannot read the module at \/nonexistent/);
  });
});

describe('bad input, in the C API (the module checks it too)', () => {
  it('refuses bad numbers with the field and the value, and never crashes', async () => {
    const raw = await rawModule();
    const w = raw.bw_world_create();
    expect(w).toBeGreaterThan(0);
    expect(raw.bw_world_set_param(w, W.dt, 0.2)).toBe(-1);
    expect(lastError(raw)).toBe('bw_world_set_param: dt: expected a time step in (0, 0.05] s, got 0.2');
    expect(raw.bw_world_set_param(w, W.dt, NaN)).toBe(-1);
    expect(lastError(raw)).toBe('bw_world_set_param: param 3: expected a finite number, got nan');
    const def = encodeDefinition(HUMANOID, [12, 15]);
    const ptr = raw.bw_malloc(def.length * 8);
    const f64 = () => new Float64Array(raw.memory.buffer, ptr, def.length);
    const tryDef = (edit: (d: Float64Array) => void) => {
      const d = def.slice();
      edit(d);
      f64().set(d);
      const h = raw.bw_character_create(w, ptr, 16);
      return h === 0 ? lastError(raw) : `created ${h}`;
    };
    expect(tryDef((d) => (d[3 * BODY_DEF_STRIDE + BODY_DEF_MASS] = -2))).toBe('bw_character_create: bodies[3].mass: expected > 0 kg, got -2');
    expect(tryDef((d) => (d[5 * BODY_DEF_STRIDE + BODY_DEF_PARENT] = 5))).toBe('bw_character_create: bodies[5].parent: expected an earlier body index, got 5');
    expect(tryDef((d) => (d[2 * BODY_DEF_STRIDE + 6] = NaN))).toBe('bw_character_create: bodies[2] field 6: expected a finite number, got nan');
    expect(tryDef((d) => (d[0 * BODY_DEF_STRIDE + 11] = 7))).toBe('bw_character_create: bodies[0].shape: expected 0 (capsule) or 1 (box), got 7');
    expect(raw.bw_character_create(w, ptr, 40)).toBe(0);
    expect(lastError(raw)).toBe('bw_character_create: body count: expected 1 to 32, got 40');
    f64().set(def);
    const c = raw.bw_character_create(w, ptr, 16);
    expect(c).toBeGreaterThan(0);
    const pose = new Float64Array(raw.memory.buffer, ptr, POSE_STRIDE);
    pose.fill(0);
    pose[6] = 1;
    expect(raw.bw_character_set_state(c, ptr, 0)).toBe(-1); // joint quaternions are all zero
    expect(lastError(raw)).toBe('bw_character_set_state: pose: quaternion 1 has length 0, expected a unit quaternion');
    expect(raw.bw_character_set_param(c, 99, 1)).toBe(-1);
    expect(raw.bw_world_step(w, -3)).toBe(-1);
    expect(lastError(raw)).toBe('bw_world_step: substeps: expected 0 to 1000000, got -3');
    expect(raw.bw_world_set_param(w, W.groundEnabled, 0)).toBe(0); // the rest pose sits at the origin
    expect(raw.bw_world_step(w, 5)).toBe(5);
    raw.bw_free(ptr);
    raw.bw_world_destroy(w);
  });
});

describe('divergence', () => {
  it('is reported by the step call, reads refuse garbage, and a snapshot restores the world', async () => {
    const p = await freshPhysics();
    const w = p.createWorld({ ground: false, gravity: [0, 0, 0], maxLinearSpeed: 50 });
    try {
      const c = w.addCharacter(HUMANOID, { passive: true });
      c.setState(restPose(1));
      const snap = w.snapshot();
      w.step(10);
      const good = new Float64Array(POSE_STRIDE);
      c.readState(good);
      w.restore(snap);
      c.applyImpulse(0, [0, 1.07, 0], [0, 62 * 80, 0]); // 80 m/s: past the 50 m/s bound
      const r = w.step(10);
      expect(r.ok).toBe(false);
      if (!r.ok) {
        expect(r.diverged).toBe(true);
        expect(r.message).toMatch(/Burst\.Physics: World\.step: bw_world_step: substep 0: character \d+: root speed 8\d\.\d+ m\/s is past the bound 50 m\/s/);
      }
      expect(() => c.readState(new Float64Array(POSE_STRIDE))).toThrow(/the world diverged; restore a snapshot/);
      expect(() => w.step(1)).toThrow(/diverged in an earlier step/);
      w.restore(snap);
      expect(w.step(10).ok).toBe(true);
      const again = new Float64Array(POSE_STRIDE);
      c.readState(again);
      expect(Array.from(again)).toEqual(Array.from(good));
    } finally {
      w.free();
    }
  });

  it('a NaN that gets into the state is caught (a NaN force from the caller is refused first)', async () => {
    const p = await freshPhysics();
    const w = p.createWorld();
    try {
      const c = w.addCharacter(HUMANOID);
      expect(() => c.applyForce(0, [0, 1, 0], [NaN, 0, 0])).toThrow(/force\[0\]: expected a finite number, got NaN/);
      // Gains so large that the products overflow to infinity: the step reports it.
      c.set({ kp: 1e300, kv: 1e300 });
      const pose = restPose(1);
      pose[7] = 0.5;
      c.setState(pose);
      const r = w.step(5);
      expect(r.ok).toBe(false);
    } finally {
      w.free();
    }
  });
});
