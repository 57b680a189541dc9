/**
 * A probe query with a known answer: one window cut out of a library clip at a given time, turned
 * about +Y and moved on the ground, with seeded noise. Searching for it should return that clip at
 * that time, with the alignment that undoes the move. Used by `burst search` and the tests.
 */
import { BODY_FRAME_STRIDE, BODY_STRIDE } from '../character/layout.ts';
import type { MotionLibrary } from '../motion/clip.ts';
import { seededRandom } from './paper-library.ts';
import type { SearchOptions, SearchQuery } from './query.ts';
import { sampleBodiesAt } from './resample.ts';
import { dcos, dsin } from '../motion/dmath.ts';

export interface ProbeOptions {
  /** Clip name (exact). */
  clip: string;
  /** Time in the clip of the window's first frame, s. */
  time: number;
  /** Turn about +Y (radians) then ground offset (x, z, metres), applied about the world origin. */
  yaw: number;
  offset: [number, number];
  /**
   * Noise: every body position gets Gaussian noise of this standard deviation (metres) per axis,
   * and every body rotation a random turn of standard deviation `noise` radians per axis
   * (1 rad per metre of noise).
   */
  noise: number;
  seed: number;
}

export interface Probe {
  query: SearchQuery;
  /** Options that make the probe's first frame the only hand-over start (0 s after the "impact"). */
  options: Partial<SearchOptions>;
  clipIndex: number;
}

const E = 'Burst.Search: probe';

/**
 * Cuts `windowFrames` frames at `rate` Hz from the clip starting at `time`, then moves them and adds
 * noise. Throws for an unknown clip name, a time outside the clip, or bad numbers.
 */
export function makeProbe(library: MotionLibrary, o: ProbeOptions, windowFrames: number, rate: number): Probe {
  const clipIndex = library.clips.findIndex((c) => c.name === o.clip);
  if (clipIndex < 0) {
    const names = library.clips.map((c) => `"${c.name}"`);
    const list = names.length === 0 ? 'the library is empty' : `clips: ${names.slice(0, 12).join(', ')}${names.length > 12 ? `, ... (${names.length} in all)` : ''}`;
    throw new Error(`${E}: no clip named "${o.clip}"; ${list}`);
  }
  const clip = library.clips[clipIndex]!;
  for (const [k, v] of [['time', o.time], ['yaw', o.yaw], ['offset x', o.offset[0]], ['offset z', o.offset[1]], ['noise', o.noise]] as const) {
    if (!Number.isFinite(v)) throw new Error(`${E}: ${k} must be a finite number, got ${v}`);
  }
  if (o.noise < 0) throw new Error(`${E}: noise must be >= 0 m, got ${o.noise}`);
  const duration = (clip.frameCount - 1) / clip.fps;
  const end = o.time + (windowFrames - 1) / rate;
  if (o.time < 0 || end > duration + 1e-9) {
    throw new Error(
      `${E}: time ${o.time} s: "${clip.name}" lasts ${duration.toFixed(3)} s, and a ${windowFrames}-frame window from there needs until ${end.toFixed(3)} s; ` +
        `use a time from 0 to ${Math.max(0, duration - (windowFrames - 1) / rate).toFixed(3)} s`,
    );
  }
  const bodies = new Float32Array(windowFrames * BODY_FRAME_STRIDE);
  for (let i = 0; i < windowFrames; i++) sampleBodiesAt(clip.bodies, clip.frameCount, clip.fps, o.time + i / rate, bodies, i * BODY_FRAME_STRIDE);
  const c = dcos(o.yaw);
  const s = dsin(o.yaw);
  const sh = dsin(o.yaw / 2);
  const ch = dcos(o.yaw / 2);
  const r = seededRandom(o.seed);
  const gauss = () => Math.sqrt(-2 * Math.log(1 - r())) * dcos(2 * Math.PI * r());
  for (let k = 0; k < bodies.length; k += BODY_STRIDE) {
    const x = bodies[k]!;
    const z = bodies[k + 2]!;
    bodies[k] = c * x + s * z + o.offset[0] + o.noise * gauss();
    bodies[k + 1] = bodies[k + 1]! + o.noise * gauss();
    bodies[k + 2] = -s * x + c * z + o.offset[1] + o.noise * gauss();
    // Turn: (0, sin(yaw/2), 0, cos(yaw/2)) * q, then a small random turn n * q.
    const qx = bodies[k + 3]!, qy = bodies[k + 4]!, qz = bodies[k + 5]!, qw = bodies[k + 6]!;
    let x1 = ch * qx + sh * qz;
    let y1 = ch * qy + sh * qw;
    let z1 = ch * qz - sh * qx;
    let w1 = ch * qw - sh * qy;
    if (o.noise > 0) {
      const ax = 0.5 * o.noise * gauss();
      const ay = 0.5 * o.noise * gauss();
      const az = 0.5 * o.noise * gauss();
      // (ax, ay, az, 1) * q, normalised below: a turn by the rotation vector ~2a.
      const x2 = x1 + ax * w1 + ay * z1 - az * y1;
      const y2 = y1 - ax * z1 + ay * w1 + az * x1;
      const z2 = z1 + ax * y1 - ay * x1 + az * w1;
      const w2 = w1 - ax * x1 - ay * y1 - az * z1;
      x1 = x2;
      y1 = y2;
      z1 = z2;
      w1 = w2;
      const n = 1 / Math.hypot(x1, y1, z1, w1);
      x1 *= n;
      y1 *= n;
      z1 *= n;
      w1 *= n;
    }
    bodies[k + 3] = x1;
    bodies[k + 4] = y1;
    bodies[k + 5] = z1;
    bodies[k + 6] = w1;
  }
  return {
    query: { bodies, rate, contactEndTime: 0 },
    options: { earliest: 0, latest: 0, contactLimit: 0 },
    clipIndex,
  };
}
