/**
 * A game's hit (respondToImpulse) audited from its frames, as quality-audit.ts audits a strike:
 * over a fixed grid of hits on a walker and a runner (two moments of each clip, 8 horizontal
 * directions, 3 sizes of impulse on the chest), the rules of the believable-responses issue that
 * apply without an attacker. The no-hit counterfactual is the recipient's clip played on from the
 * hit, placed where the game's character stood (computeImpulseResponse's previousMotion).
 */
import { POSE_STRIDE, VEL_STRIDE, BODY_FRAME_STRIDE } from '../src/core/character/layout.ts';
import type { CharacterDefinition } from '../src/core/character/types.ts';
import type { MotionLibrary } from '../src/core/motion/clip.ts';
import { centreOfMass, computeBodyTransforms } from '../src/core/motion/fk.ts';
import { clipDuration, samplePose, samplePoseVelocity } from '../src/core/motion/sample.ts';
import { computeImpulseResponse, previousMotion } from '../src/core/response/impulse.ts';
import { trackPose } from '../src/core/response/scene.ts';
import type { ResponseContext } from '../src/core/response/pipeline.ts';
import type { ImpulseScenario, ResponseResult } from '../src/core/response/types.ts';
import { deepestBelowGround, departure, floating, plantedSlide, RULES, sim2Bodies, stepSpeeds } from './quality-audit.ts';

/** The grid's hits: clip, moment, direction (degrees about +Y from +Z) and impulse (N s) on the chest. */
export interface GridHit {
  clip: string;
  time: number;
  directionDeg: number;
  impulse: number;
}

export const IMPULSE_GRID_CLIPS = ['humanoid3d_walk', 'humanoid3d_run'] as const;
export const IMPULSE_GRID_TIMES: readonly number[] = [0.3, 0.6];
export const IMPULSE_GRID_SIZES: readonly number[] = [40, 90, 150];

/** The 96 hits of the grid. */
export function impulseGrid(): GridHit[] {
  const out: GridHit[] = [];
  for (const clip of IMPULSE_GRID_CLIPS) {
    for (const time of IMPULSE_GRID_TIMES) {
      for (let d = 0; d < 8; d++) for (const impulse of IMPULSE_GRID_SIZES) out.push({ clip, time, directionDeg: d * 45, impulse });
    }
  }
  return out;
}

/** The chest (body 2) of the clip's pose at the hit's moment is struck horizontally, 0.35 m above the root. */
export function impulseScenario(library: MotionLibrary, h: GridHit): ImpulseScenario {
  const clip = library.clips.find((c) => c.name === h.clip);
  if (!clip) throw new Error(`impulse-audit: no clip "${h.clip}"`);
  const pose = new Float32Array(POSE_STRIDE), velocity = new Float32Array(VEL_STRIDE);
  samplePose(clip, h.time, pose);
  samplePoseVelocity(clip, h.time, velocity);
  const a = (h.directionDeg * Math.PI) / 180;
  return {
    pose, velocity, recipientClip: h.clip, recipientTime: h.time, body: 2,
    point: [pose[0]!, pose[1]! + 0.35, pose[2]!], impulse: [h.impulse * Math.sin(a), 0, h.impulse * Math.cos(a)],
  };
}

/** What the audit finds in one game's hit. */
export interface ImpulseAudit {
  hit: GridHit;
  clip: string;
  transitionTime: number;
  /** The centre of mass's displacement along the impulse's direction beyond the no-hit motion's, RULES.pushTime after the hit, m. */
  pushAlong: number;
  peakJointSpeed: number;
  peakRootSpeed: number;
  /** The fastest the found clip's own frames and simulation 2's turn a joint and move the root. */
  ownJointSpeed: number;
  ownRootSpeed: number;
  groundPenetrationCm: number;
  footSkateCm: number;
  departureCm: number;
  floatCm: number;
}

export function auditImpulse(def: CharacterDefinition, library: MotionLibrary, h: GridHit, s: ImpulseScenario, r: ResponseResult): ImpulseAudit {
  const n = r.frameCount, fps = r.fps, rp = r.recipient.poses;
  const rb = new Float32Array(n * BODY_FRAME_STRIDE);
  computeBodyTransforms(def, rp, n, rb);
  const t1 = Math.round(r.transition!.end * fps);
  // The no-hit motion: the clip on from the hit, where the game's character stands.
  const prev = previousMotion(library.clips.find((c) => c.name === s.recipientClip)!, s);
  const k = Math.min(n - 1, Math.round(RULES.pushTime * fps));
  const cf = new Float32Array(POSE_STRIDE);
  trackPose(prev, Math.min(clipDuration(prev.clip) - s.recipientTime, k / fps), cf);
  const cfb = new Float32Array(BODY_FRAME_STRIDE);
  computeBodyTransforms(def, cf, 1, cfb);
  const c1 = [0, 0, 0], c0 = [0, 0, 0];
  centreOfMass(def, rb, c1, k * BODY_FRAME_STRIDE);
  centreOfMass(def, cfb, c0, 0);
  const ih = Math.hypot(s.impulse[0], s.impulse[2]) || 1;
  const pushAlong = ((c1[0]! - c0[0]!) * s.impulse[0] + (c1[2]! - c0[2]!) * s.impulse[2]) / ih;
  const speeds = stepSpeeds(rp, 0, Math.min(t1 + 1, n - 1), fps);
  const clip = library.clips.find((c) => c.name === r.match!.clip)!;
  const own = stepSpeeds(clip.poses, 0, clip.frameCount - 1, clip.fps);
  const s2 = sim2Bodies(def, r);
  const sim = r.simulations!.sim2;
  const simOwn = stepSpeeds(sim.poses, 0, sim.frameCount - 1, fps);
  return {
    hit: h,
    clip: r.match!.clip,
    transitionTime: t1 / fps,
    pushAlong,
    peakJointSpeed: speeds.joint,
    peakRootSpeed: speeds.root,
    ownJointSpeed: Math.max(own.joint, simOwn.joint),
    ownRootSpeed: Math.max(own.root, simOwn.root),
    groundPenetrationCm: deepestBelowGround(def, rb, n) * 100,
    footSkateCm: plantedSlide(def, rb, 0, t1, fps, s2) * 100,
    departureCm: departure(def, rb, s2, 0, t1) * 100,
    floatCm: floating(def, rb, s2, n) * 100,
  };
}

/** Which of the rules one audit fails (null where it holds). */
export function impulseFailures(a: ImpulseAudit): Record<'pushAlong' | 'jointSpeed' | 'rootSpeed' | 'groundPenetration' | 'footSkate' | 'departure' | 'floating', boolean> {
  return {
    pushAlong: !(a.pushAlong > 0),
    jointSpeed: a.peakJointSpeed > Math.max(RULES.maxJointSpeed, a.ownJointSpeed) + 1e-6,
    rootSpeed: a.peakRootSpeed > Math.max(RULES.maxRootSpeed, a.ownRootSpeed) + 1e-6,
    groundPenetration: a.groundPenetrationCm > RULES.maxGroundPenetrationCm,
    footSkate: a.footSkateCm > 5,
    departure: a.departureCm > RULES.maxDepartureCm,
    floating: a.floatCm > RULES.maxFloatCm,
  };
}

/** Runs and audits the grid's hits (with the result's simulations, for the figures that read them). */
export async function auditImpulseGrid(ctx: ResponseContext, hits: GridHit[]): Promise<ImpulseAudit[]> {
  const out: ImpulseAudit[] = [];
  for (const h of hits) {
    const s = impulseScenario(ctx.library, h);
    out.push(auditImpulse(ctx.character, ctx.library, h, s, await computeImpulseResponse(ctx, s, { simulations: true })));
  }
  return out;
}

export function describeHit(h: GridHit): string {
  return `${h.clip.replace('humanoid3d_', '')} at ${h.time} s, ${h.directionDeg} deg, ${h.impulse} N s`;
}
