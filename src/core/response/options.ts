/**
 * The response's inputs as the pipeline takes them: its services (physics, search), its tuning
 * (ResponseOptions, every field with a documented default) and the checks that resolve a scenario.
 */
import type { CharacterDefinition } from '../character/types.ts';
import type { Clip, MotionLibrary } from '../motion/clip.ts';
import type { SearchOptions, SearchQuery } from '../search/query.ts';
import type { SearchResult } from '../search/search.ts';
import type { PassRecord, PassSpec } from './passes.ts';
import type { Scenario } from './types.ts';

/** A kept pass head (pass-head.ts), as the physics service names it: its id and what it cost. */
export interface HeadRef {
  id: number;
  steps: { one: number; two: number };
  /** The recipient's poses of the head's frames (frame-major, POSE_STRIDE floats each), final in the resumed pass. */
  recipientPoses: Float32Array;
}

export interface PhysicsService {
  /** Runs a pass; from a kept head (head()) where the head fits the spec, bit-identical either way. */
  run(spec: PassSpec, from?: HeadRef | null): Promise<PassRecord>;
  /**
   * Runs the first `ticks` control ticks of `spec` and keeps them for run(spec2, head) (pass-head.ts).
   * Optional: without it simulation 2 runs whole. A service keeps its last few heads only.
   */
  head?(spec: PassSpec, ticks: number): Promise<HeadRef>;
}
export interface SearchService {
  query(q: SearchQuery, options?: Partial<SearchOptions>): Promise<SearchResult>;
}

/** Tuning of the response; every field has a documented default (DEFAULT_RESPONSE_OPTIONS). */
export interface ResponseOptions {
  /** Simulation 2's PD gains (paper: one hand-picked pair for the whole transition): kp s^-2, kv s^-1. */
  kp: number;
  kv: number;
  /** Simulation 1's weak hold of the impact pose, as a factor on kp and kv. */
  holdScale: number;
  /**
   * A factor on the hip, knee and ankle gains: the legs carry the body's weight, but the
   * inertia-scaled servo scales their torque by the small inertia of what lies below them.
   */
  legGainScale: number;
  /** The attacker's tracking gains and its root servo (natural frequency rad/s, damping ratio). */
  attackerKp: number;
  attackerKv: number;
  attackerRootOmega: number;
  attackerRootZeta: number;
  /** How long the attacker stays simulated after the impact (and at least this long after its strike), seconds. */
  attackerSimTime: number;
  attackerSimAfterStrike: number;
  /** In simulation 1 the attacker leaves this long after the characters last touched, seconds. */
  attackerLeaveAfterContact: number;
  /**
   * Both simulations step coarsely from this long after the last contact (seconds; Infinity:
   * never), in every control tick in which the attacker is gone or cannot reach the recipient
   * (near.ts), and finely again when it can. The paper needs the small step for good contact, not
   * for the bodies apart. Measured on the quality grid of 96 and the reactions grid of 72, 0 here
   * against 0.1 s after the last contact in simulation 1 alone before: no coarse tick with the
   * characters touching; diverged passes 1 -> 2, both simulation 1's coarse tail at half gains,
   * the recipient's right wrist past 500 rad/s as its hand hits the ground 0.73 and 0.83 s into
   * it (the one before is of that kind too); no rule's fails up (footSkate 8, strength 8, delay 8,
   * friction 36 -> 32), the reactions' hard hits falling or staggering the expected way 14 -> 16
   * (front and back one more each), within 60 degrees of the blow 15 -> 16, the rest the same;
   * the respond grid's substeps (a two-character one counted 2.24 single ones, as bench/physics
   * measures) 3,505 -> 2,761 a response. 0.1 s with the rule: 2,844, friction 37.
   */
  coarseAfter: number;
  /**
   * Steps a frame (1/60 s) when stepping coarsely, even (each control tick takes half): 6, steps
   * of 2.8 ms (the small step is 0.49 ms). Measured for simulation 1's tail, which holds the pose
   * at half gains, its attacker gone, on the quality grid of 96 and the reactions grid of 72
   * against 17 a frame (0.98 ms): no divergence, every rule's fails within one of before, the
   * reactions summary the same (25 of its 72 rows changed match), and simulation 1 about a
   * quarter cheaper. With coarseAfter's rule, 4 a frame: substeps 2,761 -> 2,621 a response, but
   * within 60 degrees of the blow 16 -> 14, and the kick at 270 degrees gets a second hit inside
   * its first transition (tests/wasm/response.test.ts).
   */
  coarseStepsPerFrame: number;
  /** The attacker follows its simulation for this long after the impact, then blends back over attackerBlendTime. */
  attackerFollowTime: number;
  attackerBlendTime: number;
  /** How much of the found clip plays after the transition, seconds (at most the clip's rest). */
  afterTime: number;
  /**
   * Simulation 1's ground friction over the scenario's (simulation 2 runs on the scenario's): the
   * paper's 1.0 for its 0.5, kept as a ratio so that one floor serves both passes. A slippery floor
   * then changes the naive trajectory, and so the match, too (quality grid, friction 0.2 vs 1.0:
   * 42 -> 34 of 48 pairs alike with a fixed 1.0); the search stays on a rough surface at the default.
   */
  sim1FrictionRatio: number;
  /**
   * Options passed to the search (hand-over range, weights, alternatives). The response asks for
   * 10 alternatives within 3 times the best's distance, for chooseMatch (match-choice.ts) to pass over
   * matches that walk into the attacker or back against the blow.
   */
  search: Partial<SearchOptions>;
  /**
   * The controller's least time to act: the earliest hand-over is at least the reaction delay plus
   * this (seconds), so that the active response shows before the found clip takes over.
   */
  minActiveTime: number;
  /**
   * A game's hit (respondToImpulse) keeps its first frames, up to this long and at most the
   * reaction delay, as simulation 2 makes them (burst.ts leadFrames), seconds: they do not depend
   * on the match, so onFrames hears them while the search runs, and the game can start the
   * reaction in the frame of the hit. The blend then joins the found clip over the frames after
   * them alone, and pays for it (the bench's impulses section, 96 hits on the shipped library: at
   * 0.15 s, feet that skate more than 5 cm in 6 hits against 3 at 0, bodies more than 2 cm in the
   * ground in 3 against 0). 0 (the default): the blend over the whole transition, and the frames
   * come with the result.
   */
  impulseLead: number;
  /**
   * The largest turn of the pelvis the final blend may make at the hand-over to join the found
   * clip (radians): the angle between simulation 2's pelvis at the hand-over and the placed match
   * frame's. Past it the match is chosen again (burst.ts runBurst).
   */
  maxHandoverTurn: number;
  /**
   * The search's reach term (search/reach.ts): a match costs more the farther the reach of its
   * motion (how far its centre of mass goes over the next 2 s) is from the hit's (burst.ts
   * hitReach: the no-hit motion's reach plus the blow's velocity change beyond reachStanceSpeed
   * carried for reachCarry seconds, that part at most maxBlowReach metres): reachWeight (units of the search distance)
   * per target length (at least 1 m) beyond reachTolerance of it. reachWeight 0: the paper's pose
   * distance alone.
   */
  reachWeight: number;
  reachTolerance: number;
  reachCarry: number;
  /**
   * The part of the blow's velocity change a stance absorbs without being carried off, m/s: the
   * reach target counts only what is beyond it. A standing body whose centre of mass is h = 0.9 m
   * up recovers in place while its capture point (velocity / sqrt(g / h)) stays within its
   * support, about 0.1 m from the centre of the feet: 0.1 * 3.3 = 0.33 m/s. Measured on the
   * reaction grid of 72 (strength-1 hits, the attacker's strike landing as captured): with the
   * whole velocity change carried, 8 of 24 light hits recover and 5 bob more than 12 cm down into
   * a get-up's crouch; with 0.3 m/s absorbed, 17 and 2.
   */
  reachStanceSpeed: number;
  maxBlowReach: number;
  /**
   * The two characters may come into each other by at most this much, metres: beyond it the
   * attacker is pushed back (clearance.ts pushAttackerClear), and the choice of the match charges a
   * match for the push its frames would need (match-choice.ts chooseMatch).
   */
  maxCharacterOverlap: number;
  /**
   * Half a second after the impact the response's centre of mass is at least this much farther
   * from the attacker than the no-hit motion's, metres (match-choice.ts chooseMatch, assemble.ts).
   */
  pushMargin: number;
  /**
   * The found clip is moved away from the attacker by at most this much, metres, for the push
   * (pushMargin): the move is spread over the transition as a slide.
   */
  maxMove: number;
  /**
   * The final blend starts once simulation 2's contact between the characters is over, but no
   * later than this fraction of the transition (0: at the impact, the paper's plain interpolation).
   * While the blow lands the viewer sees the physics alone: blended toward the found clip from the
   * impact on, the body was pulled into the striking limb that the simulation had just pushed it
   * off (quality grid: attacker overlaps above 2 cm 3 -> 0, the largest 5.0 -> 1.7 cm) and the
   * blow's push was diluted (push away at 0.5 s, median, strength 1 -> 2: 32 -> 33 cm with it
   * from the impact, 25 -> 35 cm held; strength fails 19 -> 17).
   */
  contactHold: number;
  /** At most this many bursts in one response: later hits each start a new one (1: the paper's single burst). */
  maxBursts: number;
  /** A new contact counts as another hit only this long after the last burst's contact ended, seconds. */
  nextHitGap: number;
  /** ... and only if the attacker's hand or foot arrives faster than this, m/s. */
  nextHitSpeed: number;
}

export const DEFAULT_RESPONSE_OPTIONS: ResponseOptions = {
  kp: 600,
  kv: 50,
  holdScale: 0.5,
  legGainScale: 5,
  attackerKp: 1500,
  attackerKv: 80,
  attackerRootOmega: 15,
  attackerRootZeta: 1,
  attackerSimTime: 0.5,
  attackerSimAfterStrike: 0.3,
  attackerLeaveAfterContact: 0.05,
  coarseAfter: 0,
  coarseStepsPerFrame: 6,
  attackerFollowTime: 4 / 30,
  attackerBlendTime: 0.25,
  afterTime: 2,
  sim1FrictionRatio: 2,
  search: { alternatives: 10, alternativeBand: 3 },
  minActiveTime: 0.15,
  impulseLead: 0,
  maxHandoverTurn: 0.8,
  reachWeight: 20,
  reachTolerance: 0.25,
  reachCarry: 1.5,
  reachStanceSpeed: 0.3,
  maxBlowReach: 2,
  maxCharacterOverlap: 0.01,
  pushMargin: 0.03,
  maxMove: 1,
  contactHold: 0.5,
  maxBursts: 4,
  nextHitGap: 0.1,
  nextHitSpeed: 1.5,
};

export interface ResponseContext {
  character: CharacterDefinition;
  library: MotionLibrary;
  physics: PhysicsService;
  search: SearchService;
  /** Window length and rate of the search database, to size simulation 1. */
  searchWindowFrames: number;
  searchRate: number;
  options?: Partial<ResponseOptions>;
}

const E = 'Burst.Respond';

export function resolveClip(lib: MotionLibrary, name: string, role: string): Clip {
  const c = lib.clips.find((x) => x.name === name);
  if (!c) {
    const names = lib.clips.slice(0, 12).map((x) => `"${x.name}"`).join(', ');
    throw new Error(`${E}: ${role}: unknown clip "${name}" (the library has ${lib.clips.length} clips: ${names}${lib.clips.length > 12 ? ', ...' : ''})`);
  }
  return c;
}

function checkNumber(name: string, v: number, lo: number, hi: number, unit: string): void {
  if (typeof v !== 'number' || !Number.isFinite(v) || v < lo || v > hi) {
    throw new Error(`${E}: ${name}: expected a number from ${lo} to ${hi} ${unit}, got ${String(v)}`);
  }
}

/** Fills the scenario's defaults and checks every field; throws a message naming the field and value. */
export function resolveScenario(
  lib: MotionLibrary, s: Scenario,
): Required<Omit<Scenario, 'distance' | 'lateral'>> & { distance: number | undefined; lateral: number | undefined } {
  const r = {
    attackerClip: s.attackerClip,
    recipientClip: s.recipientClip,
    facingDeg: s.facingDeg,
    delay: s.delay ?? 0.15,
    friction: s.friction ?? 0.5,
    distance: s.distance,
    lateral: s.lateral,
    strength: s.strength ?? 1,
    attackerStart: s.attackerStart ?? 0,
    recipientStart: s.recipientStart ?? 0,
    recipientHold: s.recipientHold ?? false,
  };
  resolveClip(lib, r.attackerClip, 'attackerClip');
  resolveClip(lib, r.recipientClip, 'recipientClip');
  checkNumber('facingDeg', r.facingDeg, -360, 360, 'degrees');
  checkNumber('delay', r.delay, 0, 0.5, 's');
  checkNumber('friction', r.friction, 0, 5, '');
  checkNumber('strength', r.strength, 0.25, 4, '(a factor on the striking limb\'s mass)');
  checkNumber('attackerStart', r.attackerStart, 0, 1e6, 's');
  checkNumber('recipientStart', r.recipientStart, 0, 1e6, 's');
  if (r.distance !== undefined) checkNumber('distance', r.distance, 0.1, 20, 'm');
  if (r.lateral !== undefined) checkNumber('lateral', r.lateral, -2, 2, 'm');
  return r;
}

