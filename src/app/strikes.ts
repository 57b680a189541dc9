/**
 * Which clips can be the strike, and what to say when a strike misses. A clip has a strike when
 * the hand or foot that strike.ts finds moves fast relative to the root (at least STRIKE_SPEED),
 * reaches out horizontally (at least STRIKE_REACH from the root) and does so above STRIKE_HEIGHT
 * (where a trunk or head is): a kick or a punch, not a walk, a run or a crawl.
 * Metres and seconds; degrees only in the text.
 */
import { BODY_FRAME_STRIDE, BODY_NAMES, BODY_STRIDE } from '../core/character/layout.ts';
import type { CharacterDefinition } from '../core/character/types.ts';
import type { Clip } from '../core/motion/clip.ts';
import { placeScene } from '../core/response/scene.ts';
import { findStrike, STRIKING_BODIES } from '../core/response/strike.ts';
import type { ResponseResult } from '../core/response/types.ts';
import { shortClipName } from './candidates.ts';

/** Least peak speed of the striking hand or foot relative to the root, m/s (a walk's foot: under 3). */
export const STRIKE_SPEED = 5;
/** Least horizontal reach of the striking body from the root at the strike, metres (a run's: under 0.6). */
export const STRIKE_REACH = 0.7;
/** Least height of the striking body at the strike, metres (a crawl's hand is on the ground). */
export const STRIKE_HEIGHT = 0.7;

const verdicts = new WeakMap<Clip, boolean>();

/** Whether `clip` holds a strike (see the file comment); cached per clip. */
export function hasStrike(clip: Clip): boolean {
  const known = verdicts.get(clip);
  if (known !== undefined) return known;
  const s = findStrike(clip, 0);
  const b = clip.bodies, fps = clip.fps;
  let rel = 0;
  for (let f = 1; f < clip.frameCount; f++) {
    const p = (f - 1) * BODY_FRAME_STRIDE, n = f * BODY_FRAME_STRIDE;
    for (const body of STRIKING_BODIES) {
      const o = body * BODY_STRIDE;
      const dx = (b[n + o]! - b[n]!) - (b[p + o]! - b[p]!);
      const dy = (b[n + o + 1]! - b[n + 1]!) - (b[p + o + 1]! - b[p + 1]!);
      const dz = (b[n + o + 2]! - b[n + 2]!) - (b[p + o + 2]! - b[p + 2]!);
      rel = Math.max(rel, Math.hypot(dx, dy, dz) * fps);
    }
  }
  const f = Math.min(clip.frameCount - 1, Math.round(s.clipTime * fps));
  const o = f * BODY_FRAME_STRIDE, q = o + s.body * BODY_STRIDE;
  const reach = Math.hypot(b[q]! - b[o]!, b[q + 2]! - b[o + 2]!);
  const verdict = rel >= STRIKE_SPEED && reach >= STRIKE_REACH && b[q + 1]! >= STRIKE_HEIGHT;
  verdicts.set(clip, verdict);
  return verdict;
}

/** "right foot": a body's name in words. */
export function bodyWords(body: number): string {
  return (BODY_NAMES[body] ?? 'striking body').replace(/([A-Z])/g, ' $1').toLowerCase();
}

/**
 * Why a strike missed, in words, with a distance to try: the automatic distance (where the strike
 * reaches into the recipient's trunk or head) of the same clips and facing, placed as the
 * pipeline places them (scene.ts).
 */
export function explainMiss(def: CharacterDefinition, r: ResponseResult, attacker: Clip, recipient: Clip): { text: string; suggestion: number } {
  const s = r.scenario;
  const opts = { facing: (s.facingDeg * Math.PI) / 180, attackerStart: s.attackerStart, recipientStart: s.recipientStart, recipientHold: s.recipientHold };
  const auto = placeScene(def, attacker, recipient, opts);
  const at = placeScene(def, attacker, recipient, { ...opts, distance: s.distance, lateral: s.lateral });
  const name = shortClipName(attacker.name);
  const limb = bodyWords(auto.strike.body);
  const suggestion = Math.round(auto.distance * 100) / 100;
  const why = at.strikeDepth < 0
    ? `at ${s.distance.toFixed(2)} m apart the ${limb} stops ${(-at.strikeDepth).toFixed(2)} m short of the recipient`
    : `the ${limb} passes the recipient at ${s.distance.toFixed(2)} m without touching it`;
  const tryText = Math.abs(suggestion - s.distance) >= 0.02
    ? `try a distance of ${suggestion.toFixed(2)} m (or 0, automatic)`
    : 'try another facing or strike';
  return { text: `the ${name} missed: ${why}; ${tryText}`, suggestion };
}
