/**
 * A response placed in the game's world. Burst builds a strike's scene in a frame of its own (the
 * attacker starts at the origin facing +Z, scene.ts); `place` puts that frame in the world: a
 * rotation `yaw` about +Y (radians), then a move by (x, z) (metres). The physics does not change
 * under such a move (flat ground, gravity along -Y), so placing the result is placing the scene.
 * Every world quantity of the result moves with it: both tracks, the roots at the impact, the
 * matches' alignments, the hand-back, the blow and the centre of mass's shift.
 */
import { POSE_STRIDE } from '../character/layout.ts';
import { dcos, dsin } from '../motion/dmath.ts';
import { headingOf, placePoint, placePose, wrapAngle, type Placement } from './placement.ts';
import type { MatchCandidate, Quality, ResponseResult } from './types.ts';

const E = 'Burst.Respond';

/** Throws `Burst.Respond: place: ...` unless `p` is { x, z, yaw } of finite numbers. */
export function checkPlacement(p: unknown): asserts p is Placement {
  const q = p as Partial<Placement> | null;
  if (typeof q !== 'object' || q === null || ![q.x, q.z, q.yaw].every((v) => typeof v === 'number' && Number.isFinite(v))) {
    throw new Error(`${E}: place: expected { x, z, yaw } (metres, metres, radians), finite numbers, got ${JSON.stringify(p)}`);
  }
}

/** The placement `inner` then `outer`: placePose(outer, placePose(inner, p)). */
function compose(outer: Placement, inner: Placement): Placement {
  const [x, z] = placePoint(outer, inner.x, inner.z);
  return { yaw: wrapAngle(inner.yaw + outer.yaw), x, z };
}

/** Rotates a horizontal vector's (x, z) at v[0], v[2] by the placement's yaw, in place. */
function turn(pl: Placement, v: number[]): void {
  const c = dcos(pl.yaw), s = dsin(pl.yaw);
  const x = v[0]!, z = v[2]!;
  v[0] = c * x + s * z;
  v[2] = -s * x + c * z;
}

function placeMatch<T extends MatchCandidate>(pl: Placement, m: T): T {
  return { ...m, alignment: compose(pl, m.alignment) };
}

function placeQuality(pl: Placement, q: Quality): Quality {
  const comShift: [number, number, number] = [...q.comShift];
  turn(pl, comShift);
  return { ...q, comShift };
}

/** The result placed in the world by `pl` (a new result; its frame arrays are moved in place). */
export function placeResult(r: ResponseResult, pl: Placement): ResponseResult {
  for (const poses of [r.recipient.poses, r.attacker.poses]) {
    for (let o = 0; o < poses.length; o += POSE_STRIDE) placePose(pl, poses, o);
  }
  const root = (p: [number, number, number]): [number, number, number] => {
    if (!Number.isFinite(p[0])) return p;
    const [x, z] = placePoint(pl, p[0], p[2]);
    return [x, p[1], z];
  };
  const blow = r.blow && { ...r.blow, impulse: [...r.blow.impulse] as [number, number, number] };
  if (blow) turn(pl, blow.impulse);
  return {
    ...r,
    scenario: { ...r.scenario, attackerRootAtImpact: root(r.scenario.attackerRootAtImpact), recipientRootAtImpact: root(r.scenario.recipientRootAtImpact) },
    match: r.match && { ...placeMatch(pl, r.match), alternatives: r.match.alternatives.map((m) => placeMatch(pl, m)) },
    blow,
    quality: r.quality && placeQuality(pl, r.quality),
    laterHits: r.laterHits.map((h) => ({ ...h, match: { ...placeMatch(pl, h.match), alternatives: h.match.alternatives.map((m) => placeMatch(pl, m)) }, quality: placeQuality(pl, h.quality) })),
    handBack: r.handBack && {
      ...r.handBack,
      placement: compose(pl, r.handBack.placement),
      // The placed last frame's root itself (the float32 the track holds).
      position: [...r.recipient.poses.subarray(r.recipient.poses.length - POSE_STRIDE, r.recipient.poses.length - POSE_STRIDE + 3)] as [number, number, number],
      heading: headingOf(r.recipient.poses, r.recipient.poses.length - POSE_STRIDE + 3),
    },
  };
}
