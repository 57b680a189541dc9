/**
 * What the page shows: both characters' world body transforms for every display frame
 * (frameCount * BODY_FRAME_STRIDE floats each, computed once per result by forward kinematics),
 * the recipient's segment labels, the impact and transition times and the Figure 1 plot data.
 * Built from a ResponseResult, or, before the first result (or without a responder), from the
 * two clips played kinematically, facing each other.
 */
import { BODY_FRAME_STRIDE, BODY_STRIDE, POSE_ROOT_POS, POSE_ROOT_ROT } from '../core/character/layout.ts';
import type { CharacterDefinition } from '../core/character/types.ts';
import type { Clip } from '../core/motion/clip.ts';
import { bodyTransformsOf } from '../core/motion/fk.ts';
import type { ResponseResult } from '../core/response/types.ts';
import type { FightView } from './camera-rig.ts';
import type { Controls } from './controls-state.ts';
import type { PlotCurve, PlotData } from './render/figure1-painter.ts';
import type { SimulationGhost, SimulationGhosts } from './render/protocol.ts';
import { headingOf } from './sampling.ts';

/** The waist is the joint that carries the abdomen: body 1's frame origin. */
const WAIST_BODY = 1;

export interface Shown {
  kind: 'preview' | 'response';
  fps: number;
  frameCount: number;
  /** Seconds: (frameCount - 1) / fps. */
  duration: number;
  recipient: Float32Array;
  attacker: Float32Array;
  segment: Uint8Array | null;
  impactTime: number;
  transition: { start: number; end: number } | null;
  /** Later hits (a one-two): impact and transition, scene seconds. */
  later: { impactTime: number; transition: { start: number; end: number } }[];
  plot: PlotData;
  result: ResponseResult | null;
  /** The fight's centre on the ground (x, z, metres) and its radius: the shadow and the Figure 2 row follow it. */
  focus: { x: number; z: number; radius: number };
  /** What the camera frames: every body of both characters over the whole response, and the line between them. */
  view: FightView;
  /** The recipient in the first burst's simulations 1 and 2 (body frames from the impact), for their ghosts; null each without them. */
  sims: SimulationGhosts;
}

/** The box around every body origin of both characters in every frame, and the horizontal line from the attacker to the recipient at `frame`. */
export function fightView(a: Float32Array, b: Float32Array, frame: number): FightView {
  const min: [number, number, number] = [Infinity, Infinity, Infinity];
  const max: [number, number, number] = [-Infinity, -Infinity, -Infinity];
  for (const track of [a, b]) {
    for (let o = 0; o + 2 < track.length; o += BODY_STRIDE) {
      for (let k = 0; k < 3; k++) {
        const v = track[o + k]!;
        if (v < min[k]!) min[k] = v;
        if (v > max[k]!) max[k] = v;
      }
    }
  }
  const o = frame * BODY_FRAME_STRIDE;
  let lx = b[o]! - a[o]!, lz = b[o + 2]! - a[o + 2]!;
  const n = Math.hypot(lx, lz);
  if (n < 1e-6) { lx = 0; lz = 1; } else { lx /= n; lz /= n; }
  return { min, max, line: [lx, lz] };
}

function waistOf(bodies: Float32Array, frameCount: number): Float32Array {
  const y = new Float32Array(frameCount);
  for (let i = 0; i < frameCount; i++) y[i] = bodies[i * BODY_FRAME_STRIDE + WAIST_BODY * BODY_STRIDE + 1]!;
  return y;
}

function focusOf(a: Float32Array, b: Float32Array, frame: number): Shown['focus'] {
  const o = frame * BODY_FRAME_STRIDE;
  const ax = a[o]!, az = a[o + 2]!, bx = b[o]!, bz = b[o + 2]!;
  const half = Math.hypot(ax - bx, az - bz) / 2;
  return { x: (ax + bx) / 2, z: (az + bz) / 2, radius: half + 1.4 };
}

/** A trajectory sampled from the impact (times count from it) on scene time; as long as both arrays. */
function curve(times: Float32Array, y: Float32Array, impactTime: number): PlotCurve {
  const n = Math.min(times.length, y.length);
  const t = new Float32Array(n);
  for (let i = 0; i < n; i++) t[i] = times[i]! + Math.max(0, impactTime);
  return { times: t, y: y.subarray(0, n) };
}

/** A simulation pass of a result as its ghost draws it: body frames from the pass's first frame, on scene time. */
function ghostOf(def: CharacterDefinition, r: ResponseResult, pass: NonNullable<ResponseResult['simulations']>['sim1']): SimulationGhost {
  return { bodies: bodyTransformsOf(def, pass.poses, pass.frameCount), frameCount: pass.frameCount, fps: r.fps, from: pass.fromFrame / r.fps };
}

export function shownFromResult(def: CharacterDefinition, r: ResponseResult): Shown {
  const n = r.frameCount;
  const recipient = bodyTransformsOf(def, r.recipient.poses, n);
  const attacker = bodyTransformsOf(def, r.attacker.poses, n);
  const tr = r.trajectories;
  const impactTime = r.contact ? r.impactTime : -1;
  const later = (r.laterHits ?? []).map((h) => ({ impactTime: h.impactTime, transition: h.transition }));
  const plot: PlotData = {
    duration: (n - 1) / r.fps,
    fps: r.fps,
    waist: waistOf(recipient, n),
    segment: r.recipient.segment,
    impactTime,
    transition: r.transition,
    later,
    sim1: tr ? curve(tr.times, tr.sim1WaistY, impactTime) : null,
    sim2: tr ? curve(tr.times, tr.sim2WaistY, impactTime) : null,
    blend: tr ? curve(tr.times, tr.blendWaistY, impactTime) : null,
  };
  const impactFrame = impactTime >= 0 ? Math.min(n - 1, Math.round(impactTime * r.fps)) : 0;
  return {
    kind: 'response',
    fps: r.fps,
    frameCount: n,
    duration: plot.duration,
    recipient,
    attacker,
    segment: r.recipient.segment,
    impactTime,
    transition: r.transition,
    later,
    plot,
    result: r,
    focus: focusOf(recipient, attacker, impactFrame),
    view: fightView(attacker, recipient, impactFrame),
    sims: r.simulations ? { sim1: ghostOf(def, r, r.simulations.sim1), sim2: ghostOf(def, r, r.simulations.sim2) } : { sim1: null, sim2: null },
  };
}

/** Rotates body frames about +Y by yaw then moves them by (x, z), in place. */
function placeBodies(bodies: Float32Array, yaw: number, x: number, z: number): void {
  const c = Math.cos(yaw), s = Math.sin(yaw);
  const hs = Math.sin(yaw / 2), hc = Math.cos(yaw / 2);
  for (let o = 0; o < bodies.length; o += BODY_STRIDE) {
    const px = bodies[o]!, pz = bodies[o + 2]!;
    bodies[o] = c * px + s * pz + x;
    bodies[o + 2] = -s * px + c * pz + z;
    const qx = bodies[o + 3]!, qy = bodies[o + 4]!, qz = bodies[o + 5]!, qw = bodies[o + 6]!;
    bodies[o + 3] = hc * qx + hs * qz;
    bodies[o + 4] = hc * qy + hs * qw;
    bodies[o + 5] = hc * qz - hs * qx;
    bodies[o + 6] = hc * qw - hs * qy;
  }
}

/** A clip's body frames resampled to `fps` for `frames` frames (clamping at its end), placed so
 * that its first root sits at (x, z) with heading `heading`. */
function placedClip(clip: Clip, fps: number, frames: number, x: number, z: number, heading: number): Float32Array {
  const out = new Float32Array(frames * BODY_FRAME_STRIDE);
  for (let i = 0; i < frames; i++) {
    const f = Math.min(clip.frameCount - 1, Math.round((i / fps) * clip.fps));
    out.set(clip.bodies.subarray(f * BODY_FRAME_STRIDE, (f + 1) * BODY_FRAME_STRIDE), i * BODY_FRAME_STRIDE);
  }
  const p = clip.poses;
  const h = headingOf(p, POSE_ROOT_ROT);
  const yaw = heading - h;
  const c = Math.cos(yaw), s = Math.sin(yaw);
  const rx = p[POSE_ROOT_POS]!, rz = p[POSE_ROOT_POS + 2]!;
  placeBodies(out, yaw, x - (c * rx + s * rz), z - (-s * rx + c * rz));
  return out;
}

/**
 * The two clips played as captured, the attacker at the origin facing +Z and the recipient
 * `distance` metres ahead of it (1 m when automatic), turned by the facing control. No physics.
 */
export function shownFromPreview(attackerClip: Clip, recipientClip: Clip, c: Controls): Shown {
  const fps = 30;
  const seconds = Math.min(6, Math.max(1, (recipientClip.frameCount - 1) / recipientClip.fps));
  const n = Math.round(seconds * fps) + 1;
  const d = c.distance > 0 ? c.distance : 1.4;
  const attacker = placedClip(attackerClip, fps, n, 0, 0, 0);
  const recipient = placedClip(recipientClip, fps, n, 0, d, Math.PI - (c.facingDeg * Math.PI) / 180);
  const segment = new Uint8Array(n);
  const plot: PlotData = {
    duration: (n - 1) / fps,
    fps,
    waist: waistOf(recipient, n),
    segment,
    impactTime: -1,
    transition: null,
    later: [],
    sim1: null,
    sim2: null,
    blend: null,
  };
  return {
    kind: 'preview', fps, frameCount: n, duration: plot.duration, recipient, attacker, segment,
    impactTime: -1, transition: null, later: [], plot, result: null, focus: focusOf(recipient, attacker, 0),
    view: fightView(attacker, recipient, 0),
    sims: { sim1: null, sim2: null },
  };
}
