import { describe, expect, it } from 'vitest';
import { HUMANOID } from '../../src/core/character/humanoid.ts';
import { POSE_STRIDE } from '../../src/core/character/layout.ts';
import { freshPhysics } from './load.ts';
import { restPose } from './scene.ts';

describe('create and destroy', () => {
  it('10,000 create/destroy cycles leave the wasm heap where it was', async () => {
    const p = await freshPhysics();
    const pose = restPose(1);
    const cycle = (i: number) => {
      const w = p.createWorld({ friction: 0.5 + (i % 3) * 0.1 });
      const a = w.addCharacter(HUMANOID);
      a.setState(pose);
      if (i % 10 === 0) {
        // Now and then a second character, a step with contacts and a snapshot.
        const b = w.addCharacter(HUMANOID, { passive: true });
        b.setState(restPose(1, 0, 0.3));
        w.step(2);
        w.snapshot();
        if (i % 20 === 0) b.free();
      }
      w.free();
    };
    for (let i = 0; i < 50; i++) cycle(i); // warm up the allocator and the transfer buffer
    const heap = p.heapUsed(), memory = p.memoryBytes();
    for (let i = 0; i < 10_000; i++) cycle(i);
    expect(p.heapUsed()).toBe(heap);
    expect(p.memoryBytes()).toBe(memory);
    // And the heap did hold something while a world was alive (the measure is not blind).
    const w = p.createWorld();
    w.addCharacter(HUMANOID);
    expect(p.heapUsed()).toBeGreaterThan(heap + 10_000);
    w.free();
    expect(p.heapUsed()).toBe(heap);
  });

  it('use after free throws a clear error, and free is idempotent', async () => {
    const p = await freshPhysics();
    const w = p.createWorld();
    const c = w.addCharacter(HUMANOID);
    const d = w.addCharacter(HUMANOID);
    c.free();
    c.free();
    expect(() => c.setState(restPose(1))).toThrow('Burst.Physics: Character.setState: the character was freed');
    expect(w.characters).toEqual([d]);
    w.free();
    w.free();
    expect(() => w.step(1)).toThrow('Burst.Physics: World.step: the world was freed');
    expect(() => d.readState(new Float64Array(POSE_STRIDE))).toThrow(/Character\.readState: the character was freed/);
    expect(d.freed).toBe(true);
  });

  it('a stale handle is refused by the module itself (generational handles)', async () => {
    const p = await freshPhysics();
    const w = p.createWorld();
    const c = w.addCharacter(HUMANOID);
    const h = c.handle, wh = w.handle;
    w.free();
    const w2 = p.createWorld();
    const c2 = w2.addCharacter(HUMANOID);
    // Same slots, new generations.
    expect(c2.handle & 0xfff).toBe(h & 0xfff);
    expect(c2.handle).not.toBe(h);
    expect(w2.handle).not.toBe(wh);
    const { rawModule } = await import('./load.ts');
    const raw = await rawModule();
    const wa = raw.bw_world_create();
    const ca = raw.bw_character_create(wa, 0, 0);
    expect(ca).toBe(0);
    raw.bw_world_destroy(wa);
    expect(raw.bw_world_step(wa, 1)).toBe(-1);
    const msg = (() => {
      const u8 = new Uint8Array(raw.memory.buffer);
      let s = '';
      for (let i = raw.bw_last_error(); u8[i] !== 0; i++) s += String.fromCharCode(u8[i]!);
      return s;
    })();
    expect(msg).toBe(`bw_world_step: world handle ${wa} is not a live world (destroyed, or never created)`);
    w2.free();
  });
});
