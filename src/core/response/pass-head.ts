/**
 * A pass's head, kept: simulation 2's first control ticks, until the reaction delay is over,
 * depend on the scenario alone (the controller tracks the previous motion until then, desired.ts),
 * not on the clip the search finds. So the physics runs them while the search runs (the page's two
 * workers side by side), keeps the world's state at their end (World.snapshot, bit-exact), and
 * simulation 2 carries on from there once the match is known (and again for a second match, the
 * re-asked search of burst.ts). The blow's contact falls in those ticks: they are the pass's fine
 * steps with both characters in the world, its dearest part.
 *
 * A resumed pass is the whole pass, bit for bit: runPassFrom resumes only a spec that agrees with
 * the head's over every input the head's ticks read (start states, gains, scales, the targets of
 * those ticks, the attacker's, the friction, the step rule), and runs the whole pass otherwise.
 */
import { JOINT_COUNT, POSE_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import type { World } from '../physics/world.ts';
import { PassRun, runPass, targetVelocities, type PassState } from './pass-run.ts';
import type { PassCharacter, PassRecord, PassSpec } from './passes.ts';

/** A pass stopped after its first `state.tick` control ticks, to be resumed (runPassFrom). */
export interface PassHead {
  spec: PassSpec;
  state: PassState;
  /** The world at the head's end (its characters as state.attackerIn says); null if the head diverged. */
  snapshot: Float64Array | null;
  /** The head's record: its first `recorded` frames, and its steps (the head's cost). */
  rec: PassRecord;
  recorded: number;
}

/** Runs the first `ticks` control ticks of `spec` in `world` (which must hold no characters) and keeps them. */
export function runHead(world: World, def: CharacterDefinition, spec: PassSpec, ticks: number): PassHead {
  const run = PassRun.fresh(world, def, spec);
  try {
    run.advance(ticks);
    const state = run.state();
    const snapshot = run.rec.diverged === null ? world.snapshot() : null;
    return { spec, state, snapshot, rec: run.rec, recorded: run.lastGood + 1 };
  } finally {
    run.close();
  }
}

/** Runs `spec` in `world`, from `head` where it fits the spec (headFits), else from its start. */
export function runPassFrom(world: World, def: CharacterDefinition, spec: PassSpec, head: PassHead | null): PassRecord {
  if (!head || head.snapshot === null || !headFits(head, spec)) return runPass(world, def, spec);
  const run = PassRun.resumed(world, def, spec, head.state, head.snapshot, head.rec, head.recorded);
  try {
    run.advance(run.ticks);
  } finally {
    run.close();
  }
  return run.rec;
}

/** Whether `spec` reads, over the head's ticks, exactly what the head's spec did (bit for bit). */
export function headFits(head: PassHead, spec: PassSpec): boolean {
  const h = head.spec, ticks = head.state.tick;
  if (ticks > (spec.frames - 1) * 2) return false;
  if (h.friction !== spec.friction || h.coarseAfter !== spec.coarseAfter || h.coarseSteps !== spec.coarseSteps) return false;
  if (!sameImpulse(h.impulse, spec.impulse)) return false;
  if ((h.blow === undefined) !== (spec.blow === undefined)) return false;
  if (h.blow && spec.blow && (h.blow.window !== spec.blow.window || h.blow.bodies.join() !== spec.blow.bodies.join())) return false;
  if (!characterFits(h.recipient, spec.recipient, ticks)) return false;
  if ((h.attacker === null) !== (spec.attacker === null)) return false;
  return h.attacker === null || characterFits(h.attacker, spec.attacker!, ticks);
}

function sameImpulse(a: PassSpec['impulse'], b: PassSpec['impulse']): boolean {
  if (a === undefined || b === undefined) return a === b;
  return a.body === b.body && a.point.every((v, i) => v === b.point[i]) && a.impulse.every((v, i) => v === b.impulse[i]);
}

function characterFits(a: PassCharacter, b: PassCharacter, ticks: number): boolean {
  if (a.kp !== b.kp || a.kv !== b.kv || a.passiveTicks !== b.passiveTicks || a.activeTicks !== b.activeTicks) return false;
  if (a.leaveAfterContact !== b.leaveAfterContact || a.stayTicks !== b.stayTicks || (a.feedForward ?? false) !== (b.feedForward ?? false)) return false;
  if (!sameBits(a.pose, b.pose) || !sameBits(a.vel, b.vel) || !sameOptional(a.gainScales, b.gainScales) || !sameOptional(a.massScales, b.massScales)) return false;
  const stride = 4 * JOINT_COUNT;
  if (!sameRows(a.targets, b.targets, stride, ticks)) return false;
  if (a.feedForward) {
    // Tick t's target velocity reads its target and the next (zero at the last): the same where
    // both have targets past the head's ticks and those agree one tick further, else compared.
    const past = a.targets.length / stride > ticks && b.targets.length / stride > ticks;
    if (past ? !sameRows(a.targets, b.targets, stride, ticks + 1) : !sameRows(targetVelocities(a.targets), targetVelocities(b.targets), 3 * JOINT_COUNT, ticks)) return false;
  }
  if ((a.rootServo === undefined) !== (b.rootServo === undefined)) return false;
  if (a.rootServo && b.rootServo) {
    if (a.rootServo.omega !== b.rootServo.omega || a.rootServo.zeta !== b.rootServo.zeta) return false;
    // The servo reads ticks t and t + 1 (rootServo, clamped to its last pose).
    if (!sameRows(a.rootServo.poses, b.rootServo.poses, POSE_STRIDE, ticks + 1)) return false;
  }
  return true;
}

/** Rows 0 .. ticks - 1 as a pass reads them (each array's row clamped to its last) are the same bits. */
function sameRows(a: Float32Array | Float64Array, b: Float32Array | Float64Array, stride: number, ticks: number): boolean {
  const na = a.length / stride, nb = b.length / stride;
  for (let t = 0; t < ticks; t++) {
    const ra = Math.min(t, na - 1) * stride, rb = Math.min(t, nb - 1) * stride;
    for (let k = 0; k < stride; k++) if (!Object.is(a[ra + k], b[rb + k])) return false;
  }
  return true;
}

function sameOptional(a: Float32Array | undefined, b: Float32Array | undefined): boolean {
  return a === undefined || b === undefined ? a === b : sameBits(a, b);
}

function sameBits(a: ArrayLike<number>, b: ArrayLike<number>): boolean {
  if (a.length !== b.length) return false;
  for (let i = 0; i < a.length; i++) if (!Object.is(a[i], b[i])) return false;
  return true;
}
