/**
 * A fixed physics scenario whose result is hashed, so that Node and the page (or a worker) can be
 * checked to compute identical numbers: two HUMANOIDs, one standing under PD, one thrown at it,
 * on the ground, 0.5 s at dt 0.0005 s, then every pose, velocity and body transform hashed bit by
 * bit (FNV-1a over the bytes of the Float64Array). Runs in about 20 ms.
 */
import { HUMANOID } from '../character/humanoid.ts';
import { BODY_FRAME_STRIDE, POSE_JOINT_ROT, POSE_STRIDE, VEL_STRIDE } from '../character/layout.ts';
import type { Physics } from './index.ts';
import { dcos, dsin } from '../motion/dmath.ts';

/** Returns 16 hex digits identifying the scenario's exact result on this module. */
export function physicsFingerprint(physics: Physics): string {
  const world = physics.createWorld({ friction: 0.8 });
  try {
    const a = world.addCharacter(HUMANOID, { kp: 800, kv: 50 });
    const b = world.addCharacter(HUMANOID, { passive: true });
    const pose = new Float64Array(POSE_STRIDE);
    for (let j = 0; j <= 15; j++) pose[6 + 4 * j] = 1;
    pose[1] = 0.882;
    a.setState(pose);
    const target = pose.slice();
    for (let j = 0; j < 15; j++) {
      const angle = 0.1 * dsin(j + 1);
      target[POSE_JOINT_ROT + 4 * j] = dsin(angle / 2);
      target[POSE_JOINT_ROT + 4 * j + 3] = dcos(angle / 2);
    }
    a.setTargets(target, POSE_JOINT_ROT);
    const pb = pose.slice();
    pb[1] = 1.2;
    pb[2] = 0.9;
    pb[4] = 1; // yaw 180 degrees
    pb[6] = 0;
    const vb = new Float64Array(VEL_STRIDE);
    vb[2] = -3;
    vb[4] = 0.5;
    b.setState(pb, vb);
    const r = world.step(1000);
    if (!r.ok) throw new Error(r.message);
    const out = new Float64Array(2 * (POSE_STRIDE + VEL_STRIDE + BODY_FRAME_STRIDE));
    let o = 0;
    for (const c of [a, b]) {
      c.readState(out.subarray(o, o + POSE_STRIDE), out.subarray(o + POSE_STRIDE, o + POSE_STRIDE + VEL_STRIDE));
      o += POSE_STRIDE + VEL_STRIDE;
      c.readBodies(out, o);
      o += BODY_FRAME_STRIDE;
    }
    const bytes = new Uint8Array(out.buffer);
    // FNV-1a, 64 bits, in two 32-bit halves (no BigInt in the loop).
    let hi = 0xcbf29ce4, lo = 0x84222325;
    for (let i = 0; i < bytes.length; i++) {
      lo ^= bytes[i]!;
      // multiply (hi, lo) by the FNV prime 0x100000001b3
      const l = lo * 0x1b3;
      const h = hi * 0x1b3 + lo * 0x100 + Math.floor(l / 0x100000000);
      lo = l >>> 0;
      hi = h >>> 0;
    }
    return hi.toString(16).padStart(8, '0') + lo.toString(16).padStart(8, '0');
  } finally {
    world.free();
  }
}
