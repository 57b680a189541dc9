/**
 * Click-to-hit: a click on a body of the recipient strikes it there (the library's
 * respondToImpulse), at the frame the view shows. A hit is kept as numbers rounded as the link
 * writes them (frame, body, point in millimetres, impulse in 0.1 N s), so a link computes exactly
 * what the click computed. Hits chain: each one lands on the response the previous ones made.
 *
 * The shown response after a hit is the earlier response up to the hit's frame, then the impulse
 * response (whose frames start at the hit); the attacker plays on as before and holds its last
 * frame. Times in seconds, world metres, Y up; poses POSE_STRIDE floats a frame (layout.ts).
 */
import { POSE_STRIDE, VEL_STRIDE } from '../core/character/layout.ts';
import type { Clip } from '../core/motion/clip.ts';
import { clipDuration } from '../core/motion/sample.ts';
import { poseVelocity } from '../core/motion/sample.ts';
import { SEGMENT, type ImpulseScenario, type ResponseResult } from '../core/response/types.ts';

/** A click's hit, as the link holds it. */
export interface ClickHit {
  /** Display frame of the response it lands on (at that response's fps). */
  frame: number;
  /** Body index (layout.ts BODY_NAMES). */
  body: number;
  /** World point, metres (millimetre steps). */
  point: [number, number, number];
  /** Impulse, N s, world (0.1 N s steps). */
  impulse: [number, number, number];
}

const round = (v: number, step: number): number => Math.round(v / step) * step;
const fix = (v: number, digits: number): number => Number(v.toFixed(digits));

/** A hit with its numbers rounded as a link writes them. */
export function roundHit(h: ClickHit): ClickHit {
  return {
    frame: Math.round(h.frame),
    body: Math.round(h.body),
    point: h.point.map((v) => fix(round(v, 0.001), 3)) as [number, number, number],
    impulse: h.impulse.map((v) => fix(round(v, 0.1), 1)) as [number, number, number],
  };
}

/** "frame,body,px,py,pz,ix,iy,iz": one `hit` value of the link. */
export function hitToParam(h: ClickHit): string {
  return [h.frame, h.body, ...h.point, ...h.impulse].join(',');
}

/** Reads one `hit` value; throws a Burst.URL error naming what is wrong. */
export function hitFromParam(raw: string): ClickHit {
  const v = raw.split(',').map(Number);
  if (v.length !== 8 || !v.every(Number.isFinite)) throw new Error(`Burst.URL: hit=${raw}: expected frame,body,x,y,z,ix,iy,iz (8 numbers)`);
  if (!Number.isInteger(v[0]) || v[0]! < 0) throw new Error(`Burst.URL: hit=${raw}: the frame must be a whole number >= 0`);
  if (!Number.isInteger(v[1]) || v[1]! < 0 || v[1]! > 15) throw new Error(`Burst.URL: hit=${raw}: the body must be 0 to 15`);
  return roundHit({ frame: v[0]!, body: v[1]!, point: [v[2]!, v[3]!, v[4]!], impulse: [v[5]!, v[6]!, v[7]!] });
}

/**
 * The hit as the responder takes it: the recipient's pose at the hit's frame of `base`, its
 * velocity (a central difference over the neighbouring frames), and the clip it was playing there
 * and the time in it (before the impact: the scenario's recipient clip; after: the clip the
 * response handed back to).
 */
export function impulseScenarioOf(base: ResponseResult, hit: ClickHit, clips: Map<string, Clip>, delay: number, friction: number): ImpulseScenario {
  const n = base.frameCount, fps = base.fps, p = base.recipient.poses;
  const f = Math.min(n - 1, Math.max(0, hit.frame));
  const pose = p.slice(f * POSE_STRIDE, (f + 1) * POSE_STRIDE);
  const velocity = new Float32Array(VEL_STRIDE);
  if (n > 1) {
    const a = Math.max(0, f - 1), b = Math.min(n - 1, f + 1);
    poseVelocity(p, a * POSE_STRIDE, p, b * POSE_STRIDE, (b - a) / fps, velocity);
  }
  const { clip, time } = playingAt(base, f);
  const c = clips.get(clip);
  const duration = c ? clipDuration(c) : time;
  return {
    pose, velocity, recipientClip: clip, recipientTime: Math.min(duration, Math.max(0, time)),
    body: hit.body, point: [...hit.point], impulse: [...hit.impulse], delay, friction,
  };
}

/** The clip the recipient plays at frame f of `r`, and the time in it, seconds. */
function playingAt(r: ResponseResult, f: number): { clip: string; time: number } {
  const hb = r.handBack;
  const seg = r.recipient.segment[f] ?? SEGMENT.Before;
  if (!hb || seg === SEGMENT.Before) {
    const s = r.scenario;
    return { clip: s.recipientClip, time: s.recipientStart + (s.recipientHold ? 0 : f / r.fps) };
  }
  if (f >= hb.fromFrame) return { clip: hb.clip, time: hb.clipTimes[f - hb.fromFrame]! };
  // in the transition: the found clip, as far before its re-entry as the frame is before the hand-over
  const reentry = hb.clipTimes.length ? hb.clipTimes[0]! - 1 / r.fps : hb.clipTime;
  return { clip: hb.clip, time: reentry - (hb.fromFrame - 1 - f) / r.fps };
}

/**
 * The response shown after a hit at frame `hit.frame` of `base`: base's frames up to it, then the
 * impulse response `r` (frames from the hit on); the attacker as in `base`, holding its last frame.
 * The impact, transition, match, trajectories, quality and hand-back are the hit's, on the
 * combined timeline.
 */
export function composeHit(base: ResponseResult, hit: ClickHit, r: ResponseResult): ResponseResult {
  if (Math.abs(base.fps - r.fps) > 1e-9) throw new Error(`Burst.App: click hit: the response runs at ${r.fps} fps, the one it lands on at ${base.fps}`);
  const f = Math.min(base.frameCount - 1, Math.max(0, hit.frame));
  const n = f + r.frameCount;
  const poses = new Float32Array(n * POSE_STRIDE);
  poses.set(base.recipient.poses.subarray(0, f * POSE_STRIDE));
  poses.set(r.recipient.poses, f * POSE_STRIDE);
  const segment = new Uint8Array(n);
  segment.set(base.recipient.segment.subarray(0, f));
  segment.set(r.recipient.segment, f);
  const attacker = new Float32Array(base.attacker.poses.length ? n * POSE_STRIDE : 0);
  const aFrames = base.attacker.poses.length / POSE_STRIDE;
  for (let i = 0; i < n && aFrames > 0; i++) {
    const src = Math.min(aFrames - 1, i);
    attacker.set(base.attacker.poses.subarray(src * POSE_STRIDE, (src + 1) * POSE_STRIDE), i * POSE_STRIDE);
  }
  const t0 = f / base.fps;
  const hb = r.handBack;
  return {
    ...r,
    scenario: base.scenario,
    frameCount: n,
    impactTime: t0,
    recipient: { poses, segment },
    attacker: { poses: attacker },
    transition: r.transition && { start: t0 + r.transition.start, end: t0 + r.transition.end },
    laterHits: [],
    handBack: hb && { ...hb, fromFrame: hb.fromFrame + f },
    // the hit's own simulation passes, from the struck frame (the strike's are gone with its transition)
    ...(r.simulations !== undefined ? {
      simulations: r.simulations && {
        sim1: { ...r.simulations.sim1, fromFrame: r.simulations.sim1.fromFrame + f },
        sim2: { ...r.simulations.sim2, fromFrame: r.simulations.sim2.fromFrame + f },
      },
    } : {}),
  };
}
