/**
 * One-click scenarios for a first visit: each sets the response controls (the others keep their
 * values) and recomputes once. What each shows is checked by the browser suite
 * (tests/e2e/presets.e2e.test.ts): the knockdown falls (its pelvis under a fall's height), the
 * hard hit takes the recipient lower than the stumble, the one-two lands its second blow.
 */
import { BODY_FRAME_STRIDE, BODY_STRIDE, POSE_STRIDE } from '../core/character/layout.ts';
import type { CharacterDefinition } from '../core/character/types.ts';
import { computeBodyTransforms } from '../core/motion/fk.ts';
import { quatRotate } from '../core/motion/quat.ts';
import type { ResponseResult } from '../core/response/types.ts';
import { roundHit, type ClickHit } from './click-hit.ts';
import type { Controls } from './controls-state.ts';
import { clickImpulse } from './hit-pick.ts';

/** A second blow after the strike's, as a click hit lands it: `after` seconds after the impact, on `body`, `impulse` N s from the attacker's side. */
export interface SecondBlow {
  after: number;
  body: number;
  impulse: number;
}

export interface Preset {
  id: string;
  label: string;
  title: string;
  controls: Pick<Controls, 'attackerClip' | 'recipientClip' | 'facingDeg' | 'strength' | 'delay' | 'distance' | 'hold'>;
  /** Landed on the strike's response once it is in (the page's click-hit chain), if any. */
  second?: SecondBlow;
}

export const PRESETS: readonly Preset[] = [
  {
    // The shipped library has no fall, but it has the crawl: kicked hard from the front-left, a
    // standing walker falls flat and goes on on hands and knees. With a reaction library (burst import,
    // --library) hard hits find real falls and get-ups.
    id: 'knockdown', label: 'knockdown', title: 'a kick at 2.5x strength in a standing walker\'s front-left: knocked flat, it goes on crawling (the shipped library has no falls; add your own reaction library for those)',
    controls: { attackerClip: 'humanoid3d_kick', recipientClip: 'humanoid3d_walk', facingDeg: 45, strength: 2.5, delay: 0.15, distance: 0, hold: true },
  },
  {
    id: 'hard', label: 'hard hit', title: 'a spin kick at 2.5x strength on a walker\'s left side: it reels back and spins away on its feet (the shipped pirouette)',
    controls: { attackerClip: 'humanoid3d_spinkick', recipientClip: 'humanoid3d_walk', facingDeg: 90, strength: 2.5, delay: 0.15, distance: 0, hold: false },
  },
  {
    id: 'stumble', label: 'stumble', title: 'a kick on a walker\'s right side: it bends away from the kick, turns and walks off',
    controls: { attackerClip: 'humanoid3d_kick', recipientClip: 'humanoid3d_walk', facingDeg: -90, strength: 1, delay: 0.15, distance: 0, hold: false },
  },
  {
    // The paper's own limit ("a one-two punch would likely lead to an undesirable behavior"):
    // here the second blow is a new burst from the state the first left (click-hit.ts).
    id: 'onetwo', label: 'one-two', title: 'a punch on a standing walker, then a 70 N s blow to the head 0.35 s after it, each a burst of its own (on the shipped library the second mostly ends in a spin or a cartwheel: it has no falls)',
    controls: { attackerClip: 'humanoid3d_punch', recipientClip: 'humanoid3d_walk', facingDeg: 0, strength: 1, delay: 0.15, distance: 0, hold: true },
    second: { after: 0.35, body: 3, impulse: 70 },
  },
  {
    id: 'behind', label: 'from behind', title: 'a kick at 1.5x strength in a walker\'s back',
    controls: { attackerClip: 'humanoid3d_kick', recipientClip: 'humanoid3d_walk', facingDeg: 180, strength: 1.5, delay: 0.15, distance: 0, hold: false },
  },
];

/**
 * The second blow on a strike's response: at the frame `blow.after` after its impact (the last
 * frame at most), on the centre of `blow.body`'s shape, pushed horizontally (and a little up or
 * down, as a click's) from the attacker's root toward it. Null for a miss.
 */
export function secondBlowHit(def: CharacterDefinition, r: ResponseResult, blow: SecondBlow): ClickHit | null {
  if (!r.contact || r.frameCount < 1) return null;
  const frame = Math.min(r.frameCount - 1, Math.round((r.impactTime + blow.after) * r.fps));
  const bodies = new Float32Array(BODY_FRAME_STRIDE);
  computeBodyTransforms(def, r.recipient.poses.subarray(frame * POSE_STRIDE, (frame + 1) * POSE_STRIDE), 1, bodies);
  const o = blow.body * BODY_STRIDE;
  // The shape's centre in the world: the body's rotation applied to it, plus its position.
  const point: [number, number, number] = [0, 0, 0];
  quatRotate(bodies, o + 3, def.bodies[blow.body]!.shape.center, 0, point, 0);
  for (let i = 0; i < 3; i++) point[i]! += bodies[o + i]!;
  const a = frame * POSE_STRIDE;
  const dir: [number, number, number] = [point[0] - r.attacker.poses[a]!, 0, point[2] - r.attacker.poses[a + 2]!];
  return roundHit({ frame, body: blow.body, point, impulse: clickImpulse(dir, blow.impulse) });
}

/** The preset buttons, in a row; `apply` is called with the preset clicked. */
export function presetBar(apply: (p: Preset) => void): HTMLElement {
  const bar = document.createElement('div');
  bar.id = 'presets';
  const label = document.createElement('span');
  label.className = 'muted';
  label.textContent = 'try: ';
  bar.append(label);
  for (const p of PRESETS) {
    const b = document.createElement('button');
    b.type = 'button';
    b.textContent = p.label;
    b.title = p.title;
    b.dataset.preset = p.id;
    b.addEventListener('click', () => apply(p));
    bar.append(b);
  }
  return bar;
}
