/**
 * One simulation pass (paper sections 4 and 5): both characters set from their mocap state at the
 * impact, stepped at the small time step, the recipient under its controller (a weak hold in pass
 * one, the tracking controller after the reaction delay in pass two), the attacker tracking its
 * own clip with a root servo. Records both characters at the display rate.
 *
 * The pass runs wherever the physics is: in the physics worker in the page, in-process in Node. Its
 * spec and record are plain typed arrays, so they cross a worker boundary as transfers.
 */
import { JOINT_COUNT, POSE_JOINT_ROT, POSE_STRIDE } from '../character/layout.ts';

// The rates (rates.ts) and the pass's loop (pass-run.ts), under the names callers know them by.
export { CONTROL_RATE, RECORD_RATE, SIM_DT, SUBSTEPS_PER_TICK, TICKS_PER_FRAME } from './rates.ts';
export { PassRun, runPass, scaledDefinition, targetVelocities, type PassState } from './pass-run.ts';

export interface RootServo {
  /** Root targets: one pose (POSE layout; only the root is read) per control tick. */
  poses: Float32Array;
  /** The servo's natural frequency (rad/s) and damping ratio (Character.setRootTarget). */
  omega: number;
  zeta: number;
}

export interface PassCharacter {
  /** Mocap state at the impact: POSE_STRIDE and VEL_STRIDE floats. */
  pose: Float32Array;
  vel: Float32Array;
  kp: number;
  kv: number;
  /** Joint targets, 4 * JOINT_COUNT floats per control tick; a single tick is held for the whole pass. */
  targets: Float32Array;
  /** Control ticks during which the character is passive (no joint torques). */
  passiveTicks: number;
  rootServo?: RootServo;
  /** After this many control ticks the character leaves the world (the attacker, once its part is done). */
  activeTicks?: number;
  /** A factor on each joint's gains (JOINT_COUNT floats); default all 1. */
  gainScales?: Float32Array;
  /** The character leaves the world this long (s) after its last contact with the other one... */
  leaveAfterContact?: number;
  /** ... but not before this many control ticks (the strike must have passed). Default 0. */
  stayTicks?: number;
  /**
   * A factor on each body's mass and inertia (BODY_COUNT floats; default all 1): a strike's
   * strength is the striking limb's effective mass. The inertia-scaled servo scales its torques
   * with the same inertia, so the limb still tracks its clip as captured while it carries
   * `scale` times the momentum into the contact.
   */
  massScales?: Float32Array;
  /**
   * Whether each joint is also given its targets' angular velocity (from one control tick's target
   * to the next), so the PD follows a moving target without lagging it: a clip played back as
   * captured (the attacker's strike). Default false: the paper's PD toward a target at rest.
   */
  feedForward?: boolean;
}

export interface PassSpec {
  /** Recorded frames, frame 0 at the impact state. */
  frames: number;
  /** Coulomb friction against the ground. */
  friction: number;
  recipient: PassCharacter;
  attacker: PassCharacter | null;
  /**
   * Seconds after the last contact between the characters (or the pass's start) from which a
   * control tick takes coarseSteps / 2 steps instead of SUBSTEPS_PER_TICK, whenever there is no
   * attacker or it cannot touch the recipient within the tick (near.ts Nearness): the small step
   * is for the contact (paper section 4), not for the bodies apart (simulation 1's long tail,
   * either simulation between the blows and after them). Undefined: fine steps throughout.
   */
  coarseAfter?: number;
  /** Steps a frame (1/60 s) in a coarse tick's place, even (default 6: two ticks of 3, 2.8 ms each). */
  coarseSteps?: number;
  /** A game's hit: an impulse on a recipient body at the first substep. */
  impulse?: { body: number; point: [number, number, number]; impulse: [number, number, number] };
  /**
   * PassRecord.blowImpulse sums the contacts of the pass's first `window` seconds (default: none)
   * made by the attacker's `bodies` (the striking limb).
   */
  blow?: { window: number; bodies: readonly number[] };
}

export interface PassRecord {
  frames: number;
  /** frames * POSE_STRIDE and frames * BODY_FRAME_STRIDE floats. */
  recipientPoses: Float32Array;
  recipientBodies: Float32Array;
  /** Sum over joints of the applied torque's magnitude at each frame, N m. */
  torqueNorm: Float32Array;
  /** frames * POSE_STRIDE floats; NaN after the attacker left the world. */
  attackerPoses: Float32Array;
  /** Seconds from the impact to the last substep with contact between the characters (0: none). */
  contactEnd: number;
  /** Whether the characters touched at all during the pass. */
  touched: boolean;
  /** Total impulse the attacker's contacts gave the recipient over the pass, N s, world (x, y, z). */
  impulse: [number, number, number];
  /** The same over the spec's blow window and bodies: the strike itself, without any other pressing. */
  blowImpulse: [number, number, number];
  /** Null, or the divergence message; frames after it repeat the last good frame. */
  diverged: string | null;
  /** Physics steps the pass took with the recipient alone in the world, and with both characters (the machine-independent cost). */
  steps: { one: number; two: number };
  /** Control ticks taken from a kept head (pass-head.ts; their steps are the head's, not in `steps`); 0: the pass ran whole. */
  resumedTicks: number;
}

/** Joint targets of a pose (4 * JOINT_COUNT floats) for PassCharacter.targets. */
export function jointTargetsOf(poses: Float32Array, count: number): Float32Array {
  const stride = 4 * JOINT_COUNT;
  const out = new Float32Array(count * stride);
  for (let i = 0; i < count; i++) out.set(poses.subarray(i * POSE_STRIDE + POSE_JOINT_ROT, i * POSE_STRIDE + POSE_JOINT_ROT + stride), i * stride);
  return out;
}
