/**
 * Physics benchmark: one HUMANOID standing on the ground under PD control (targets its rest pose,
 * stiff ankles), dt = 0.0005 s, about 1 simulated second per repeat (60 calls of 33 substeps, as the
 * response pipeline steps) after a 0.1 s warm-up; the wasm
 * module in Node and the same C++ built natively with g++ -O3 (wasm/build.sh --native), run
 * alternately repeat by repeat so that both see the same machine load. Medians of the repeats.
 * Also: two characters standing face to face close enough to touch (narrowphase every substep),
 * and one character tumbling in free flight (no contacts). Progress goes to stderr.
 */
import { execFileSync, spawnSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { fileURLToPath } from 'node:url';
import { HUMANOID } from '../src/core/character/humanoid.ts';
import { POSE_JOINT_ROT, POSE_STRIDE, VEL_STRIDE } from '../src/core/character/layout.ts';
import { quatFromAxisAngle } from '../src/core/motion/quat.ts';
import { encodeDefinition, loadPhysics, type Physics } from '../src/core/physics/index.ts';
import { SUPPORT_BODIES } from '../src/core/character/layout.ts';

const root = fileURLToPath(new URL('..', import.meta.url));
const DT = 0.0005;
const WARMUP = 200;
const CHUNK = 33; // substeps per step call: one 60 Hz tick, as the response pipeline steps
const TIMED = 60 * CHUNK;
const REPEATS = 7;
const KP = 1000, KV = 60;
const ANKLE_SCALE = 200; // inertia-scaled ankles are weak (the foot is light): stiffen them to stand

function median(xs: number[]): number {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.floor(s.length / 2)]!;
}

function standingPose(x = 0, z = 0, yaw = 0): Float64Array {
  const p = new Float64Array(POSE_STRIDE);
  for (let j = 0; j <= 15; j++) p[6 + 4 * j] = 1;
  // Soles 0.5 mm above the ground (HUMANOID's rest pose: sole 0.881416 m below the root).
  p[0] = x;
  p[1] = 0.881416 + 0.0005;
  p[2] = z;
  quatFromAxisAngle(0, 1, 0, yaw, p, 3);
  return p;
}

const gainScales = Array.from({ length: 15 }, (_, j) => (j === 11 || j === 14 ? ANKLE_SCALE : 1));

function wasmStanding(p: Physics): { us: number; pose: Float64Array } {
  const w = p.createWorld({ dt: DT });
  try {
    const c = w.addCharacter(HUMANOID, { kp: KP, kv: KV });
    const pose = standingPose();
    c.setState(pose);
    c.setTargets(pose, POSE_JOINT_ROT);
    c.setGainScales(gainScales);
    w.step(WARMUP);
    const t0 = performance.now();
    for (let k = 0; k < TIMED / CHUNK; k++) {
      const r = w.step(CHUNK);
      if (!r.ok) throw new Error(r.message);
    }
    const ms = performance.now() - t0;
    const out = new Float64Array(POSE_STRIDE);
    c.readState(out);
    return { us: (ms * 1000) / TIMED, pose: out };
  } finally {
    w.free();
  }
}

function wasmTwo(p: Physics): number {
  const w = p.createWorld({ dt: DT });
  try {
    const a = w.addCharacter(HUMANOID, { kp: KP, kv: KV });
    const b = w.addCharacter(HUMANOID, { kp: KP, kv: KV });
    const pa = standingPose(0, 0), pb = standingPose(0, 0.3, Math.PI);
    for (const [c, pose] of [[a, pa], [b, pb]] as const) {
      c.setState(pose);
      c.setTargets(pose, POSE_JOINT_ROT);
      c.setGainScales(gainScales);
    }
    w.step(WARMUP);
    const t0 = performance.now();
    for (let k = 0; k < TIMED / CHUNK; k++) {
      const r = w.step(CHUNK);
      if (!r.ok) throw new Error(r.message);
    }
    return ((performance.now() - t0) * 1000) / TIMED;
  } finally {
    w.free();
  }
}

function wasmFlight(p: Physics): number {
  const w = p.createWorld({ dt: DT, ground: false, gravity: [0, 0, 0] });
  try {
    const c = w.addCharacter(HUMANOID, { kp: KP, kv: KV });
    const vel = new Float64Array(VEL_STRIDE);
    for (let i = 0; i < VEL_STRIDE; i++) vel[i] = Math.sin(i + 1);
    c.setState(standingPose(0, 0), vel);
    c.setTargets(standingPose(), POSE_JOINT_ROT);
    const t0 = performance.now();
    for (let k = 0; k < TIMED / CHUNK; k++) w.step(CHUNK);
    return ((performance.now() - t0) * 1000) / TIMED;
  } finally {
    w.free();
  }
}

/** The scenario as the native driver reads it (wasm/bench/native_bench.cpp). */
function nativeInput(): string {
  const def = encodeDefinition(HUMANOID, SUPPORT_BODIES);
  const pose = standingPose();
  const nums: number[] = [16, WARMUP, TIMED, CHUNK, 1, 1, 3, DT, KP, KV, ...def, ...pose, ...pose.subarray(POSE_JOINT_ROT), ...gainScales];
  return nums.map((v) => v.toPrecision(17)).join(' ');
}

function nativeStanding(exe: string, input: string): { us: number; pose: number[] } {
  const r = spawnSync(exe, [], { input, encoding: 'utf8' });
  if (r.status !== 0) throw new Error(`Burst.bench physics: ${exe} exited ${r.status}: ${r.stderr}`);
  const out = JSON.parse(r.stdout) as { usPerStep: number[]; pose: number[] };
  return { us: out.usPerStep[0]!, pose: out.pose };
}

function pinnedFlags(): Record<string, string> {
  const text = readFileSync(`${root}wasm/build.sh`, 'utf8');
  const flags: Record<string, string> = {};
  for (const name of ['COMMON_FLAGS', 'WASM_FLAGS', 'WASM_LINK_FLAGS', 'NATIVE_FLAGS']) {
    const m = new RegExp(`^${name}="([^"]*)"`, 'm').exec(text);
    if (m) flags[name] = m[1]!.replace('$COMMON_FLAGS', flags.COMMON_FLAGS ?? '');
  }
  return flags;
}

export default async function physicsBench(): Promise<Record<string, unknown>> {
  process.stderr.write('bench physics: building (wasm/build.sh --all; skipped when up to date)\n');
  execFileSync('bash', [`${root}wasm/build.sh`, '--all'], { stdio: ['ignore', 'ignore', 'inherit'] });
  const physics = await loadPhysics(readFileSync(`${root}wasm/dist/burst_physics.wasm`));
  const exe = `${root}wasm/dist/native/burst_bench`;
  const input = nativeInput();
  const wasmUs: number[] = [], nativeUs: number[] = [], ratios: number[] = [];
  let agreement = 0;
  // One untimed run each first: V8 compiles wasm in a baseline tier and optimizes hot code later.
  wasmStanding(physics);
  nativeStanding(exe, input);
  for (let r = 0; r < REPEATS; r++) {
    const w = wasmStanding(physics);
    const n = nativeStanding(exe, input);
    wasmUs.push(w.us);
    nativeUs.push(n.us);
    ratios.push(w.us / n.us);
    for (let i = 0; i < POSE_STRIDE; i++) agreement = Math.max(agreement, Math.abs(w.pose[i]! - n.pose[i]!));
    process.stderr.write(`bench physics: repeat ${r + 1}/${REPEATS}: wasm ${w.us.toFixed(2)} us, native ${n.us.toFixed(2)} us per substep\n`);
  }
  const two: number[] = [], flight: number[] = [];
  wasmTwo(physics);
  for (let r = 0; r < 3; r++) {
    two.push(wasmTwo(physics));
    flight.push(wasmFlight(physics));
  }
  const us = median(wasmUs), nus = median(nativeUs);
  return {
    scenario: `HUMANOID standing under PD (kp ${KP}, kv ${KV}, ankle scale ${ANKLE_SCALE}) on the ground, dt ${DT} s, ${TIMED} substeps in calls of ${CHUNK} per repeat, ${REPEATS} repeats`,
    realtimeFactor: Number((DT / (us * 1e-6)).toFixed(1)),
    nativeRealtimeFactor: Number((DT / (nus * 1e-6)).toFixed(1)),
    wasmOverNative: Number(median(ratios).toFixed(3)),
    usPerStepWasm: Number(us.toFixed(3)),
    usPerStepNative: Number(nus.toFixed(3)),
    usPerStepTwoCharactersWasm: Number(median(two).toFixed(3)),
    usPerStepFreeFlightWasm: Number(median(flight).toFixed(3)),
    // Best repeats, and the machine's load: the 2 cores are shared, so medians move with the load.
    usPerStepWasmMin: Number(Math.min(...wasmUs).toFixed(3)),
    usPerStepNativeMin: Number(Math.min(...nativeUs).toFixed(3)),
    loadAverage1min: Number(loadavg()[0]!.toFixed(2)),
    wasmNativeMaxPoseDifference: agreement,
    flags: pinnedFlags(),
  };
}
