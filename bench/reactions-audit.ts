/**
 * Issue 11's reaction grid on real reaction mocap (../shared/mocap, test data that is never
 * shipped): the shipped library plus the shared clips (each with its mirror, as `burst import`
 * makes them), kick, punch and spin kick x 8 facings x strength {1, 2, 3} against a recipient
 * standing in the shared guard stance (Idle_Ready held at 0.5 s). What was found is read from the
 * result's frames, not from the figures the code reports:
 *   - family: "fall" when the pelvis goes below FELL_PELVIS_HEIGHT within 2.5 s of the impact, "stagger"
 *     when the root has moved more than STAGGER_DISTANCE horizontally 1.5 s after it, else "recover";
 *   - direction: that horizontal root displacement (to the lowest pelvis for a fall), against the
 *     blow's horizontal direction (result.blow; the attacker-to-recipient line when the blow is
 *     under 2 N s) and against the recipient's facing at the impact (backward, forward, left, right).
 * Units: metres, seconds, degrees where a name ends in Deg.
 */
import { existsSync, readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { POSE_ROOT_ROT, POSE_STRIDE } from '../src/core/character/layout.ts';
import { bvhToClip } from '../src/core/motion/bvh-retarget.ts';
import type { Clip, MotionLibrary } from '../src/core/motion/clip.ts';
import { mirrorClip } from '../src/core/motion/clip-ops.ts';
import { mergeLibraries } from '../src/core/motion/library-file.ts';
import { loadShippedLibrary } from '../src/core/motion/node-library.ts';
import { headingOf } from '../src/core/response/placement.ts';
import { FELL_PELVIS_HEIGHT, type ResponseResult, type Scenario } from '../src/core/response/types.ts';

export const SHARED_MOCAP = join(fileURLToPath(new URL('..', import.meta.url)), '..', 'shared', 'mocap');
export const REACTION_STRIKES = ['humanoid3d_kick', 'humanoid3d_punch', 'humanoid3d_spinkick'] as const;
export const REACTION_FACINGS = [0, 45, 90, 135, 180, 225, 270, 315] as const;
export const REACTION_STRENGTHS = [1, 2, 3] as const;
/** The recipient: the shared guard stance, held. */
export const REACTION_RECIPIENT = { recipientClip: 'Idle_Ready', recipientHold: true, recipientStart: 0.5 } as const;
export const STAGGER_DISTANCE = 0.3;

/** The shared BVH files (cmu/ and reallusion-nc/), or none where ../shared/mocap is absent. */
export function sharedMocapFiles(): string[] {
  if (!existsSync(SHARED_MOCAP)) return [];
  return ['cmu', 'reallusion-nc'].flatMap((d) => {
    const dir = join(SHARED_MOCAP, d);
    return existsSync(dir) ? readdirSync(dir).filter((f) => f.endsWith('.bvh')).sort().map((f) => join(dir, f)) : [];
  });
}

/** The shipped library plus every shared clip and its mirror, imported as `burst import --map auto` does. */
export async function reactionLibrary(): Promise<MotionLibrary> {
  const clips: Clip[] = [];
  for (const f of sharedMocapFiles()) {
    const clip = bvhToClip(readFileSync(f, 'utf8'), f);
    clips.push(clip, mirrorClip(clip));
  }
  return mergeLibraries([await loadShippedLibrary(), { clips }], ['the shipped library', '../shared/mocap']);
}

export function reactionGrid(): Scenario[] {
  const out: Scenario[] = [];
  for (const strength of REACTION_STRENGTHS) for (const attackerClip of REACTION_STRIKES) for (const facingDeg of REACTION_FACINGS) out.push({ attackerClip, facingDeg, strength, ...REACTION_RECIPIENT });
  return out;
}

export type Family = 'fall' | 'stagger' | 'recover';
export type Side = 'backward' | 'forward' | 'left' | 'right' | 'none';

export interface ReactionRow {
  strike: string;
  facingDeg: number;
  strength: number;
  /** Null for a miss. */
  clip: string | null;
  clipTime: number;
  handoverTime: number;
  blowNs: number;
  family: Family;
  /** Horizontal root displacement (metres) and its angle from the blow's direction (0..180 degrees). */
  displacement: number;
  fromBlowDeg: number;
  /** The displacement's direction relative to the recipient's facing at the impact. */
  side: Side;
  /**
   * How far the pelvis drops inside the transition below its height at the impact, metres: the
   * blend pulling a body the physics kept up into the found clip's crouch (0.19 m in 0.25 s where
   * a light punch was blended into a get-up) shows as a bob down and up.
   */
  transitionDrop: number;
}

const wrapDeg = (a: number) => ((((a * 180) / Math.PI) % 360) + 540) % 360 - 180;

/** Reads one result's reaction from its frames. */
export function readReaction(s: Scenario, r: ResponseResult): ReactionRow {
  const base = { strike: s.attackerClip.replace('humanoid3d_', ''), facingDeg: s.facingDeg, strength: s.strength ?? 1 };
  if (!r.contact || !r.match) return { ...base, clip: null, clipTime: NaN, handoverTime: NaN, blowNs: 0, family: 'recover', displacement: 0, fromBlowDeg: NaN, side: 'none', transitionDrop: 0 };
  const P = r.recipient.poses, n = r.frameCount, fps = r.fps;
  const k0 = Math.round(r.impactTime * fps);
  let lowest = k0;
  for (let k = k0; k < Math.min(n, k0 + Math.round(2.5 * fps)); k++) if (P[k * POSE_STRIDE + 1]! < P[lowest * POSE_STRIDE + 1]!) lowest = k;
  const fell = P[lowest * POSE_STRIDE + 1]! < FELL_PELVIS_HEIGHT;
  const k1 = fell ? lowest : Math.min(n - 1, k0 + Math.round(1.5 * fps));
  const dx = P[k1 * POSE_STRIDE]! - P[k0 * POSE_STRIDE]!, dz = P[k1 * POSE_STRIDE + 2]! - P[k0 * POSE_STRIDE + 2]!;
  const displacement = Math.hypot(dx, dz);
  const b = r.blow?.impulse ?? [0, 0, 0];
  const bh = Math.hypot(b[0], b[2]);
  const a = r.scenario.attackerRootAtImpact, c = r.scenario.recipientRootAtImpact;
  const blowDir = bh >= 2 ? Math.atan2(b[0], b[2]) : Math.atan2(c[0] - a[0], c[2] - a[2]);
  const dir = Math.atan2(dx, dz);
  // Facing: the recipient's heading at the impact, about +Y (0 = +Z; +X is its left).
  const facing = headingOf(P, k0 * POSE_STRIDE + POSE_ROOT_ROT);
  const rel = wrapDeg(dir - facing);
  let transitionDrop = 0;
  const kT = Math.min(n - 1, Math.round((r.transition?.end ?? r.impactTime) * fps));
  for (let k = k0; k <= kT; k++) transitionDrop = Math.max(transitionDrop, P[k0 * POSE_STRIDE + 1]! - P[k * POSE_STRIDE + 1]!);
  const side: Side = displacement < 0.1 ? 'none' : Math.abs(rel) <= 45 ? 'forward' : Math.abs(rel) >= 135 ? 'backward' : rel > 0 ? 'left' : 'right';
  return {
    ...base,
    clip: r.match.clip,
    clipTime: r.match.clipTime,
    handoverTime: r.match.handoverTime,
    blowNs: Math.hypot(...b),
    family: fell ? 'fall' : displacement > STAGGER_DISTANCE ? 'stagger' : 'recover',
    displacement,
    fromBlowDeg: Math.abs(wrapDeg(dir - blowDir)),
    side,
    transitionDrop,
  };
}

/** Where the blow comes from, by facing: front (315, 0, 45), back (135, 180, 225), left side (90), right side (270). */
export function blowSide(facingDeg: number): 'front' | 'back' | 'left' | 'right' {
  const f = ((facingDeg % 360) + 360) % 360;
  if (f >= 315 || f <= 45) return 'front';
  if (f >= 135 && f <= 225) return 'back';
  return f < 180 ? 'left' : 'right';
}

/** The reaction a blow from that side should give: away from the attacker. */
export const EXPECTED_SIDE = { front: 'backward', back: 'forward', left: 'right', right: 'left' } as const;

/**
 * The reaction sides a blow from this facing may give: away from the attacker, that is the
 * EXPECTED_SIDE of every side within 45 degrees of the facing. A diagonal blow (45, 135, 225, 315)
 * lies as much toward two sides, so a reaction along the blow is classed as either (kick at 225
 * pushing forward-left, 10 degrees from the blow, reads as "left").
 */
export function expectedSides(facingDeg: number): string[] {
  const f = ((facingDeg % 360) + 360) % 360;
  const sides = [['front', 0], ['left', 90], ['back', 180], ['right', 270]] as const;
  return sides.filter(([, a]) => Math.abs(((f - a + 540) % 360) - 180) <= 45 + 1e-9).map(([s]) => EXPECTED_SIDE[s]);
}
