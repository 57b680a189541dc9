/**
 * The dynamic response's inputs and result (paper sections 4 and 5).
 *
 * Times are seconds, distances metres, angles radians unless a name ends in Deg; world frame Y up,
 * right-handed. Poses use the layout of ../character/layout.ts (POSE_STRIDE floats a frame).
 */

/** A strike between two mocap-driven characters. */
export interface Scenario {
  /** The attacker's clip (a library clip name), e.g. "humanoid3d_kick". */
  attackerClip: string;
  /** The recipient's clip, e.g. "humanoid3d_walk". */
  recipientClip: string;
  /** Recipient facing relative to the attacker, degrees: 0 faces the attacker, 180 has its back turned, 90 shows its left side. */
  facingDeg: number;
  /** Reaction delay before the active response, seconds, in [0, 0.5]. Default 0.15. */
  delay?: number;
  /** Ground friction (Coulomb mu) of the second pass. Default 0.5; the first pass runs on twice it (the paper's 1.0 for 0.5; options.sim1FrictionRatio). */
  friction?: number;
  /** Root-to-root horizontal distance at the start, metres. Default: the distance at which the strike lands on the recipient's trunk. */
  distance?: number;
  /**
   * Strike strength, 0.25 to 4: a factor on the striking limb's mass and inertia (the upper arm,
   * forearm and hand of a punch; thigh, shin and foot of a kick), so the blow carries that many
   * times the momentum of the captured strike at the captured speed and timing. Default 1.
   */
  strength?: number;
  /**
   * Sideways offset of the recipient across the strike direction at the strike's moment, metres
   * (+: to the strike's left). Default: 0, or whatever offset the placement needs for the strike
   * to land first (the resolved scenario says which).
   */
  lateral?: number;
  /** Time in the attacker clip where the scene starts, seconds. Default 0. */
  attackerStart?: number;
  /** Time in the recipient clip where the scene starts, seconds. Default 0. */
  recipientStart?: number;
  /** true: the recipient holds its pose at recipientStart (a standing stretch) instead of playing on. Default false. */
  recipientHold?: boolean;
}

/** A game's own hit: the recipient's current state and an impulse on one of its bodies, with no attacker. */
export interface ImpulseScenario {
  /** The recipient's pose now (POSE_STRIDE floats) and its velocity (VEL_STRIDE floats). */
  pose: Float32Array;
  velocity: Float32Array;
  /** The clip the recipient was playing and the time in it (for the "previous motion" of the blend). */
  recipientClip: string;
  recipientTime: number;
  /** Body index (layout.ts) that is hit, the world point (metres) and the impulse (N s, world). */
  body: number;
  point: [number, number, number];
  impulse: [number, number, number];
  delay?: number;
  friction?: number;
}

/** Which part of the recipient's motion a frame belongs to (the paper's Figure 1 colours). */
export const SEGMENT = {
  /** Mocap before the impact (blue). */
  Before: 0,
  /** The synthesized transition (red). */
  Transition: 1,
  /** The found clip after the transition (green). */
  After: 2,
} as const;

export type Segment = (typeof SEGMENT)[keyof typeof SEGMENT];

/** Cost of a candidate broken down by body group, position and orientation terms. */
export interface CostBreakdown {
  [group: string]: { position: number; orientation: number };
}

export interface MatchCandidate {
  clip: string;
  /** Time in the clip where the character re-enters motion capture, seconds. */
  clipTime: number;
  /** Hand-over time after the impact, seconds (the transition's length). */
  handoverTime: number;
  /** Root alignment mapping the clip onto the simulation: rotation about +Y (radians), then translation (x, z). */
  alignment: { yaw: number; x: number; z: number };
  distance: number;
  breakdown: CostBreakdown;
}

/**
 * A seam between two frames of the recipient's track, the last of one segment and the first of the
 * next (the splice-in: the last mocap frame before the impact and the transition's first; the
 * splice-out: the transition's last frame and the found clip's next). A figure is null where a
 * frame it needs is missing (no frame on one side of the seam, or no second frame beyond it).
 */
export interface SpliceQuality {
  /** Worst rotation change across the seam, root or any joint, degrees (the short arc, 0..180). */
  poseDeg: number | null;
  /**
   * Largest change of the root's linear velocity, m/s, at either frame of the seam: the step into
   * the frame against the step out of it (a pop across the seam shows at both).
   */
  rootVelocityJump: number | null;
  /** Largest change of a joint's (or the root's) angular velocity at either frame of the seam, rad/s, the same way. */
  jointSpeedJump: number | null;
}

/** Quality figures of a response, measured from its output frames (quality.ts, measureResponseQuality). */
export interface Quality {
  spliceIn: SpliceQuality;
  spliceOut: SpliceQuality;
  /**
   * Fastest rotation of the recipient's root or any joint between consecutive frames of the
   * transition (frames t0 to t1 + 1, so the splice-out is included), rad/s: the short-arc angle of
   * the step times fps. 40 rad/s is a fast strike; a flip by 170 degrees in one 60 fps frame reads 178.
   */
  peakJointSpeed: number;
  /** Fastest the recipient's root moves between consecutive frames of the transition (as peakJointSpeed), m/s. */
  peakRootSpeed: number;
  /**
   * Deepest interpenetration of any recipient body with any attacker body, their capsule proxies
   * (proxies.ts), over every frame of the result, centimetres (0 if they never overlap).
   */
  characterPenetrationCm: number;
  /** Deepest any body of either character goes below the ground (y = 0), exact shapes, over every frame of the result, centimetres. */
  groundPenetrationCm: number;
  /**
   * Largest horizontal slide of a planted foot from the impact to the end of the transition,
   * centimetres: how far the sole's contact point slides over a planted interval (quality.ts
   * footSkate; PLANTED_HEIGHT says when a foot is planted).
   */
  footSkateCm: number;
  /** The recipient's centre-of-mass displacement from the impact to the end of the transition, metres, world [x, y, z]. */
  comShift: [number, number, number];
  /** The pelvis goes below FELL_PELVIS_HEIGHT at any frame from the impact on. */
  fell: boolean;
  /**
   * How long the active controller acts: the transition's length minus the reaction delay,
   * seconds (negative: the hand-over came before the delay ran out).
   */
  activeTime: number;
}

/** Wall time of each stage, ms, summed over every burst of the response (later hits included). */
export interface Timings {
  sim1Ms: number;
  searchMs: number;
  sim2Ms: number;
  blendMs: number;
  totalMs: number;
  /**
   * The physics steps the response took (every pass of every burst), with the recipient alone in
   * the world and with both characters: its cost in units no machine changes. `besideSearch`: those
   * of them that can run while the search runs (simulation 2's head, pass-head.ts), which they do
   * where the physics and the search have a worker each (the page's responder).
   */
  physicsSteps: { one: number; two: number; besideSearch: { one: number; two: number } };
}

/** One character's motion at the display rate. */
export interface Track {
  /** frameCount * POSE_STRIDE floats. */
  poses: Float32Array;
}

/**
 * Where a response leaves the recipient, for a game to play on from: the clip the last burst
 * found, its placement in the world, and the clip time at each frame after the transition.
 */
export interface HandBack {
  /** The found clip (a library clip name) the recipient ends in, and whether it is a mirrored copy. */
  clip: string;
  mirrored: boolean;
  /**
   * The clip's placement in the world: a rotation `yaw` about +Y (radians) then a translation
   * (x, z, metres) of the clip's root (placement.ts placePose). The frames from fromFrame on are
   * the clip so placed (their roots lifted where a body would go below the ground).
   */
  placement: { yaw: number; x: number; z: number };
  /** The clip time at the last frame, seconds: play the clip on from here. */
  clipTime: number;
  /** The root's world position (metres) and heading (radians, the yaw of the pelvis's +Z) at the last frame. */
  position: [number, number, number];
  heading: number;
  /** The first frame after the transition (frameCount when the clip ends at the hand-over). */
  fromFrame: number;
  /** The clip time at every frame from fromFrame to the last, seconds (frameCount - fromFrame values). */
  clipTimes: Float32Array;
}

/**
 * One physics pass of a response's first burst, the recipient as simulated (paper Figure 1):
 * simulation 1, the naive response the search compares with the library, or simulation 2, the
 * active response the final blend starts from. Frame 0 is the burst's start (the impact), at the
 * result's fps (RECORD_RATE): the result's frame fromFrame, but for the root's height, which the
 * result's track may have lifted out of the ground afterwards (by millimetres; assemble.ts
 * keepAboveGround), while a pass is as simulated.
 */
export interface SimulationPass {
  /** The frame of the result's tracks its frame 0 coincides with (the impact frame). */
  fromFrame: number;
  frameCount: number;
  /** frameCount * POSE_STRIDE floats (layout.ts), world frame (placed by `place` like the tracks). Owned by the result. */
  poses: Float32Array;
}

export interface ResponseResult {
  /** Whether any contact happened; if not, the clips simply play through and match/transition are null. */
  contact: boolean;
  /** The scenario as resolved: every default filled in, and each root's world position at the impact (metres). */
  scenario: Required<Scenario> & {
    attackerRootAtImpact: [number, number, number];
    recipientRootAtImpact: [number, number, number];
  };
  /** Display rate, frames per second, and the number of frames of both tracks. */
  fps: number;
  frameCount: number;
  /** Scene time of the impact (the rewound mocap frame where simulation starts), seconds; -1 without contact. */
  impactTime: number;
  recipient: Track & { segment: Uint8Array };
  attacker: Track;
  match: (MatchCandidate & { alternatives: MatchCandidate[] }) | null;
  /** Scene times of the transition, seconds. */
  transition: { start: number; end: number } | null;
  /**
   * The blow: the impulse of the attacker's contacts on the recipient up to 0.2 s after the
   * strike's moment (N s, world [x, y, z]; what presses on after it is not the blow) in simulation
   * 1, where the body holds its pose (so it measures the strike, not the reaction: simulation 2's
   * controller, acting after the delay, can shorten the contact); the search's reach target is
   * made from it. And the time from the impact to the end of the contact shown, simulation 2's (s).
   * Null without contact, and for a game's own hit (whose impulse is the one it gave).
   */
  blow: { impulse: [number, number, number]; contactTime: number } | null;
  /**
   * Trajectories for the plots, sampled at `fps` from the impact: the waist (abdomen joint) height of
   * simulation 1, simulation 2 and the final blend, metres; and simulation 2's applied torque norm
   * (N m, summed over joints) per frame.
   */
  trajectories: {
    times: Float32Array;
    sim1WaistY: Float32Array;
    sim2WaistY: Float32Array;
    blendWaistY: Float32Array;
    sim2TorqueNorm: Float32Array;
  } | null;
  timings: Timings;
  quality: Quality | null;
  /**
   * Later hits during or after the transition (a one-two punch): each started a new burst from the
   * state at that moment; the tracks above already include them. Empty for a single hit.
   */
  laterHits: { impactTime: number; match: MatchCandidate & { alternatives: MatchCandidate[] }; transition: { start: number; end: number }; quality: Quality }[];
  /** Anything the caller should know, e.g. a simulation pass that diverged (it then holds its last good frame). */
  warnings: string[];
  /** Where the response leaves the recipient (the last burst's found clip); null without contact. */
  handBack: HandBack | null;
  /**
   * Only when asked for (respond(scenario, { simulations: true })): the recipient's poses in the
   * first burst's two physics passes. Simulation 1 runs as long as the search needs (the latest
   * hand-over plus a search window), simulation 2 for the transition (its K + 1 frames). Null
   * without contact. Absent unless asked for.
   */
  simulations?: { sim1: SimulationPass; sim2: SimulationPass } | null;
}

/**
 * Pelvis height below which a result counts as a fall, metres. Measured on the captured clips:
 * standing is 0.85-0.89 m (DeepMimic) and 0.67-0.70 m in the shared guard stance; the captured
 * dodges and parries duck to 0.48-0.59 m; the captured falls reach 0.09-0.27 m.
 */
export const FELL_PELVIS_HEIGHT = 0.35;
