/**
 * Game-step benchmark (issue 15, goal 3): what one standing character costs per 1/60 s game frame,
 * Burst against Havok (@babylonjs/havok, its wasm in Node, a dev dependency used only here), side by
 * side in one process, repeat by repeat so that both see the same machine load.
 *
 * The body is HUMANOID in both (bench/game-step-model.ts): the same 16 capsules and boxes, masses,
 * centres of mass and principal inertias, on a ground plane, the soles 0.5 mm above it, in the rest
 * pose, every joint targeting the identity, friction 1. In Havok each body is a free rigid body
 * and each of the 15 joints a 6-DOF constraint, linear axes locked (a ball and socket) and each
 * angular axis a SPRING_FORCE motor targeting 0 with Burst's PD gains in torque units: stiffness
 * kp * I and damping kv * I, I the diagonal of Burst's rest-pose subtree inertia about the pivot,
 * ankles scaled like bench/physics.bench.ts. The differences that stay: Havok solves iterative
 * constraints over maximal coordinates, with rigid contacts, one solver step per HP_World_Step (no
 * substep or iteration setting in its API; substeps here are more HP_World_Step calls per frame,
 * with HP_World_SetIdealStepTime set to the step); Burst integrates a reduced-coordinate
 * btMultiBody with its stable PD (the full 3x3 inertias, implicit damping) and penalty contacts at
 * the foot corners. Neither has self-collision. Havok's bodies are kept awake (ALWAYS_ACTIVE): a
 * sleeping body would cost nothing and show nothing about a character a game moves every frame.
 *
 * Each run simulates SECONDS of game frames; a game loop's accumulator decides each frame's
 * substeps. The pelvis height is read once a frame (inside the timing, as a game reads its state);
 * a run stands if it never moves more than TOLERANCE from its start. Medians of REPEATS timed runs,
 * after one untimed run of each setting (V8 optimizes hot wasm later). Progress goes to stderr.
 */
import HavokPhysics, { type HavokPhysicsWithBindings, type HP_BodyId } from '@babylonjs/havok';
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { loadavg } from 'node:os';
import { fileURLToPath } from 'node:url';
import { HUMANOID, HUMANOID_STANDING_ROOT_HEIGHT } from '../src/core/character/humanoid.ts';
import { POSE_JOINT_ROT, POSE_STRIDE } from '../src/core/character/layout.ts';
import { loadPhysics, type Physics } from '../src/core/physics/index.ts';
import { median, rigidBodies, standingCheck, substepSchedule, subtreeInertia } from './game-step-model.ts';

const root = fileURLToPath(new URL('..', import.meta.url));
const FRAME = 1 / 60;
const SECONDS = 3;
const FRAMES = Math.round(SECONDS / FRAME);
const REPEATS = 9;
const TOLERANCE = 0.03; // m: "within a few cm" of the start
const KP = 1000, KV = 60; // Burst's defaults, as bench/physics.bench.ts
const ANKLE_SCALE = 200;
const START_HEIGHT = HUMANOID_STANDING_ROOT_HEIGHT + 0.0005;
/** Substeps tried, seconds: the paper's 0.5 ms up to a whole frame (1/60 s), the last three 3, 2 and 1 a frame. */
const BURST_SUBSTEPS = [0.0005, 0.00075, 0.001, 0.002, 0.004, FRAME / 3, FRAME / 2, FRAME];
const HAVOK_STEPS_PER_FRAME = [1, 2, 4];
/** Burst's two foot-contact models (WorldOptions.contactMass): the foot's own mass, and the character's through its joints. */
const CONTACT_MASSES = ['foot', 'articulated'] as const;
type ContactMass = (typeof CONTACT_MASSES)[number];

interface Run {
  us: number;
  maxDeviation: number;
  /** The first frame outside the tolerance, -1 if none. */
  firstOutside: number;
  stands: boolean;
}

const gainScales = Array.from({ length: 15 }, (_, j) => (j === 11 || j === 14 ? ANKLE_SCALE : 1));

function burstRun(p: Physics, dt: number, contactMass: ContactMass): Run {
  const w = p.createWorld({ dt, contactMass });
  try {
    const c = w.addCharacter(HUMANOID, { kp: KP, kv: KV });
    const pose = new Float64Array(POSE_STRIDE);
    for (let j = 0; j <= 15; j++) pose[6 + 4 * j] = 1;
    pose[1] = START_HEIGHT;
    c.setState(pose);
    c.setTargets(pose, POSE_JOINT_ROT);
    c.setGainScales(gainScales);
    const schedule = substepSchedule(FRAME, dt, FRAMES);
    const heights = new Float64Array(FRAMES);
    let diverged = false;
    const t0 = performance.now();
    for (let f = 0; f < FRAMES; f++) {
      if (!w.step(schedule[f]!).ok) {
        diverged = true;
        heights.fill(NaN, f);
        break;
      }
      c.readState(pose);
      heights[f] = pose[1]!;
    }
    const us = ((performance.now() - t0) * 1000) / FRAMES;
    const s = standingCheck(heights, START_HEIGHT, TOLERANCE);
    return { us, ...s, stands: s.stands && !diverged };
  } finally {
    w.free();
  }
}

function check(hk: HavokPhysicsWithBindings, r: unknown, what: string): void {
  if (r !== hk.Result.RESULT_OK) throw new Error(`Burst.bench game-step: Havok ${what}: ${String(r)}`);
}
function made<T>(hk: HavokPhysicsWithBindings, r: [unknown, T], what: string): T {
  check(hk, r[0], what);
  return r[1];
}

/** One Havok world: the ground and HUMANOID as above; returns its handles and a release. */
function havokScene(hk: HavokPhysicsWithBindings, step: number) {
  const world = made(hk, hk.HP_World_Create(), 'HP_World_Create');
  check(hk, hk.HP_World_SetGravity(world, [0, -9.81, 0]), 'HP_World_SetGravity');
  check(hk, hk.HP_World_SetIdealStepTime(world, step), 'HP_World_SetIdealStepTime');
  // Friction 1 as Burst's default; no bounce. Characters are layer 1, the ground layer 2, and a
  // character's bodies never touch each other (as in Burst without selfCollision).
  const material: Parameters<typeof hk.HP_Shape_SetMaterial>[1] = [1, 1, 0, hk.MaterialCombine.MINIMUM, hk.MaterialCombine.MAXIMUM];
  const shapes = [made(hk, hk.HP_Shape_CreateBox([0, -0.5, 0], [0, 0, 0, 1], [40, 1, 40]), 'ground box')];
  const ground = made(hk, hk.HP_Body_Create(), 'HP_Body_Create');
  check(hk, hk.HP_Shape_SetMaterial(shapes[0]!, material), 'ground material');
  check(hk, hk.HP_Shape_SetFilterInfo(shapes[0]!, [2, 1]), 'ground filter');
  check(hk, hk.HP_Body_SetShape(ground, shapes[0]!), 'ground shape');
  check(hk, hk.HP_Body_SetMotionType(ground, hk.MotionType.STATIC), 'ground motion');
  check(hk, hk.HP_Body_SetQTransform(ground, [[0, 0, 0], [0, 0, 0, 1]]), 'ground transform');
  check(hk, hk.HP_World_AddBody(world, ground, false), 'ground add');
  const bodies: HP_BodyId[] = rigidBodies(HUMANOID, START_HEIGHT).map((rb) => {
    const s = rb.shape;
    const shape = s.kind === 'capsule'
      ? made(hk, hk.HP_Shape_CreateCapsule(s.pointA, s.pointB, s.radius), 'capsule')
      : made(hk, hk.HP_Shape_CreateBox(s.center, [0, 0, 0, 1], s.extents), 'box');
    shapes.push(shape);
    check(hk, hk.HP_Shape_SetMaterial(shape, material), 'body material');
    check(hk, hk.HP_Shape_SetFilterInfo(shape, [1, 2]), 'body filter');
    const body = made(hk, hk.HP_Body_Create(), 'HP_Body_Create');
    check(hk, hk.HP_Body_SetShape(body, shape), 'body shape');
    check(hk, hk.HP_Body_SetMotionType(body, hk.MotionType.DYNAMIC), 'body motion');
    check(hk, hk.HP_Body_SetMassProperties(body, rb.massProperties), 'body mass');
    check(hk, hk.HP_Body_SetQTransform(body, [rb.restPosition, [0, 0, 0, 1]]), 'body transform');
    check(hk, hk.HP_World_AddBody(world, body, false), 'body add');
    check(hk, hk.HP_Body_SetActivationControl(body, hk.ActivationControl.ALWAYS_ACTIVE), 'body activation');
    return body;
  });
  const A = hk.ConstraintAxis;
  const constraints = HUMANOID.bodies.slice(1).map((def, j) => {
    const b = j + 1;
    const c = made(hk, hk.HP_Constraint_Create(), 'HP_Constraint_Create');
    check(hk, hk.HP_Constraint_SetParentBody(c, bodies[def.parent]!), 'parent');
    check(hk, hk.HP_Constraint_SetChildBody(c, bodies[b]!), 'child');
    check(hk, hk.HP_Constraint_SetAnchorInParent(c, def.jointOffset, [1, 0, 0], [0, 1, 0]), 'parent anchor');
    check(hk, hk.HP_Constraint_SetAnchorInChild(c, [0, 0, 0], [1, 0, 0], [0, 1, 0]), 'child anchor');
    check(hk, hk.HP_Constraint_SetCollisionsEnabled(c, 0), 'collisions');
    for (const ax of [A.LINEAR_X, A.LINEAR_Y, A.LINEAR_Z]) {
      check(hk, hk.HP_Constraint_SetAxisMode(c, ax, hk.ConstraintAxisLimitMode.LOCKED), 'linear lock');
    }
    const inertia = subtreeInertia(HUMANOID, b);
    [A.ANGULAR_X, A.ANGULAR_Y, A.ANGULAR_Z].forEach((ax, k) => {
      // A spring motor's position target cannot be set (RESULT_INVALIDARGS) and starts at 0, the
      // rest pose: the target here. kp * I and kv * I are N m/rad and N m s/rad.
      check(hk, hk.HP_Constraint_SetAxisMode(c, ax, hk.ConstraintAxisLimitMode.FREE), 'angular free');
      check(hk, hk.HP_Constraint_SetAxisMotorType(c, ax, hk.ConstraintMotorType.SPRING_FORCE), 'motor type');
      check(hk, hk.HP_Constraint_SetAxisMotorStiffness(c, ax, KP * gainScales[j]! * inertia[k]!), 'motor stiffness');
      check(hk, hk.HP_Constraint_SetAxisMotorDamping(c, ax, KV * gainScales[j]! * inertia[k]!), 'motor damping');
      check(hk, hk.HP_Constraint_SetAxisMotorVelocityTarget(c, ax, 0), 'motor velocity');
      check(hk, hk.HP_Constraint_SetAxisMotorMaxForce(c, ax, 1e9), 'motor max force');
      const [r, target] = hk.HP_Constraint_GetAxisMotorPositionTarget(c, ax);
      check(hk, r, 'motor target');
      if (target !== 0) throw new Error(`Burst.bench game-step: Havok motor target ${target}, expected 0`);
    });
    return c;
  });
  const free = () => {
    for (const c of constraints) hk.HP_Constraint_Release(c);
    for (const b of [ground, ...bodies]) {
      hk.HP_World_RemoveBody(world, b);
      hk.HP_Body_Release(b);
    }
    for (const s of shapes) hk.HP_Shape_Release(s);
    hk.HP_World_Release(world);
  };
  return { world, pelvis: bodies[0]!, free };
}

function havokRun(hk: HavokPhysicsWithBindings, stepsPerFrame: number): Run {
  const step = FRAME / stepsPerFrame;
  const scene = havokScene(hk, step);
  try {
    const heights = new Float64Array(FRAMES);
    const t0 = performance.now();
    for (let f = 0; f < FRAMES; f++) {
      for (let s = 0; s < stepsPerFrame; s++) check(hk, hk.HP_World_Step(scene.world, step), 'HP_World_Step');
      heights[f] = hk.HP_Body_GetQTransform(scene.pelvis)[1][0][1];
    }
    const us = ((performance.now() - t0) * 1000) / FRAMES;
    const s = standingCheck(heights, START_HEIGHT, TOLERANCE);
    return { us, ...s };
  } finally {
    scene.free();
  }
}

/** Havok's own mass properties of each shape (at its default density) against HUMANOID's, per kg. */
function havokInertiaAgreement(hk: HavokPhysicsWithBindings): number {
  let worst = 0;
  for (const rb of rigidBodies(HUMANOID, 0)) {
    const s = rb.shape;
    const shape = s.kind === 'capsule'
      ? made(hk, hk.HP_Shape_CreateCapsule(s.pointA, s.pointB, s.radius), 'capsule')
      : made(hk, hk.HP_Shape_CreateBox(s.center, [0, 0, 0, 1], s.extents), 'box');
    const [com, , perKg] = made(hk, hk.HP_Shape_BuildMassProperties(shape), 'mass properties');
    hk.HP_Shape_Release(shape);
    for (let i = 0; i < 3; i++) {
      worst = Math.max(worst, Math.abs(perKg[i]! / rb.massProperties[2][i]! - 1), Math.abs(com[i]! - rb.massProperties[0][i]!));
    }
  }
  return worst;
}

function summary(runs: Run[]) {
  return {
    stands: runs.every((r) => r.stands),
    maxPelvisDeviationM: Number(Math.max(...runs.map((r) => r.maxDeviation)).toFixed(4)),
    // The earliest time, over the repeats, at which the pelvis left the tolerance (null: never).
    leftToleranceAtS: runs.some((r) => r.firstOutside >= 0)
      ? Number((Math.min(...runs.filter((r) => r.firstOutside >= 0).map((r) => r.firstOutside + 1)) * FRAME).toFixed(3))
      : null,
    usPerFrame: Number(median(runs.map((r) => r.us)).toFixed(1)),
    usPerFrameMin: Number(Math.min(...runs.map((r) => r.us)).toFixed(1)),
  };
}

export default async function gameStepBench(): Promise<Record<string, unknown>> {
  const physics = await loadPhysics(readFileSync(`${root}wasm/dist/burst_physics.wasm`));
  const require = createRequire(import.meta.url);
  const hkPath = require.resolve('@babylonjs/havok/lib/esm/HavokPhysics.wasm');
  const hkVersion = (JSON.parse(readFileSync(new URL('../../package.json', `file://${hkPath}`), 'utf8')) as { version: string }).version;
  const wasmBinary = readFileSync(hkPath);
  const hk = await HavokPhysics({ wasmBinary: wasmBinary.buffer.slice(wasmBinary.byteOffset, wasmBinary.byteOffset + wasmBinary.byteLength) });
  for (const n of HAVOK_STEPS_PER_FRAME) havokRun(hk, n);
  for (const cm of CONTACT_MASSES) for (const dt of BURST_SUBSTEPS) burstRun(physics, dt, cm);
  const havok = new Map<number, Run[]>(HAVOK_STEPS_PER_FRAME.map((n) => [n, []]));
  const key = (cm: ContactMass, dt: number) => `${cm} ${dt}`;
  const runs = new Map<string, Run[]>(CONTACT_MASSES.flatMap((cm) => BURST_SUBSTEPS.map((dt) => [key(cm, dt), []] as [string, Run[]])));
  for (let r = 0; r < REPEATS; r++) {
    for (const n of HAVOK_STEPS_PER_FRAME) havok.get(n)!.push(havokRun(hk, n));
    for (const cm of CONTACT_MASSES) for (const dt of BURST_SUBSTEPS) runs.get(key(cm, dt))!.push(burstRun(physics, dt, cm));
    const line = [...HAVOK_STEPS_PER_FRAME.map((n) => `havok x${n} ${havok.get(n)![r]!.us.toFixed(0)}`),
      ...CONTACT_MASSES.flatMap((cm) => BURST_SUBSTEPS.map((dt) => `burst ${cm} ${dt * 1000} ms ${runs.get(key(cm, dt))![r]!.us.toFixed(0)}`))];
    process.stderr.write(`bench game-step: repeat ${r + 1}/${REPEATS}: us per frame: ${line.join(', ')}\n`);
  }
  const havokOut = HAVOK_STEPS_PER_FRAME.map((n) => ({ stepsPerFrame: n, stepS: Number((FRAME / n).toPrecision(4)), ...summary(havok.get(n)!) }));
  const outOf = (cm: ContactMass) => BURST_SUBSTEPS.map((dt) => ({ substepS: dt, substepsPerFrame: Number((FRAME / dt).toFixed(3)), ...summary(runs.get(key(cm, dt))!) }));
  const byModel = Object.fromEntries(CONTACT_MASSES.map((cm) => [cm, outOf(cm)])) as Record<ContactMass, ReturnType<typeof outOf>>;
  // Each model at its largest substep that stands; the comparison takes the cheaper of the two per frame.
  const largestOf = (cm: ContactMass) => [...byModel[cm]].reverse().find((b) => b.stands) ?? null;
  const standing = CONTACT_MASSES.map((cm) => ({ cm, at: largestOf(cm) })).filter((x) => x.at !== null);
  const best = standing.sort((a, b) => a.at!.usPerFrame - b.at!.usPerFrame)[0] ?? null;
  const burstOut = byModel.foot;
  const largest = best?.at ?? null;
  const burst = new Map<number, Run[]>(BURST_SUBSTEPS.map((dt) => [dt, runs.get(key(best?.cm ?? 'foot', dt))!]));
  const havokFrame = havokOut.find((h) => h.stands) ?? null;
  return {
    scenario: `HUMANOID standing in its rest pose on the ground, ${SECONDS} s of 1/60 s frames per run, ${REPEATS} repeats after one untimed run; stands: pelvis height within ${TOLERANCE} m of its start at every frame. PD kp ${KP} s^-2, kv ${KV} s^-1 (times the subtree inertia), ankles x${ANKLE_SCALE}`,
    havokVersion: hkVersion,
    havokModel: 'free rigid bodies, 6-DOF constraints (linear locked, angular SPRING_FORCE motors to 0 at kp I and kv I, I the diagonal of the rest-pose subtree inertia), rigid contacts, one solver step per HP_World_Step, bodies ALWAYS_ACTIVE',
    burstModel: 'btMultiBody, stable PD with the full 3x3 subtree inertias, penalty foot contacts (contactMass foot: integrated against the foot\'s own mass; articulated: against the character\'s through its joints)',
    havokShapeInertiaVsHumanoid: Number(havokInertiaAgreement(hk).toExponential(2)),
    havok: havokOut,
    burst: burstOut,
    burstArticulated: byModel.articulated,
    burstLargestStableSubstepSByContactMass: Object.fromEntries(CONTACT_MASSES.map((cm) => [cm, largestOf(cm)?.substepS ?? null])),
    burstContactMassCompared: best?.cm ?? null,
    burstLargestStableSubstepS: largest?.substepS ?? null,
    burstUsPerFrameAtLargestStable: largest?.usPerFrame ?? null,
    havokStepsPerFrameCompared: havokFrame?.stepsPerFrame ?? null,
    havokUsPerFrameCompared: havokFrame?.usPerFrame ?? null,
    burstOverHavokPerFrame: largest && havokFrame ? Number((largest.usPerFrame / havokFrame.usPerFrame).toFixed(2)) : null,
    // The same, repeat by repeat (the two runs seconds apart, so under the same load), then the median.
    burstOverHavokPerFrameMedianOfRepeats: largest && havokFrame
      ? Number(median(burst.get(largest.substepS)!.map((b, r) => b.us / havok.get(havokFrame.stepsPerFrame)![r]!.us)).toFixed(2))
      : null,
    burstOverHavokPerFrameFastestRuns: largest && havokFrame ? Number((largest.usPerFrameMin / havokFrame.usPerFrameMin).toFixed(2)) : null,
    // The same ratio against each Havok setting that stands, keyed by Havok steps per frame.
    burstOverHavokByStepsPerFrame: largest
      ? Object.fromEntries(havokOut.filter((h) => h.stands).map((h) => [h.stepsPerFrame, Number((largest.usPerFrame / h.usPerFrame).toFixed(2))]))
      : null,
    loadAverage1min: Number(loadavg()[0]!.toFixed(2)),
  };
}
