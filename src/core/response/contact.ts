/**
 * The kinematic contact check (paper section 5: "looks for the first contact at 30 fps"), made
 * swept: between two checks at CONTACT_CHECK_RATE a hand or foot moving at 10 m/s travels 33 cm,
 * several times its own thickness, so a check that only looks at the 30 fps frames steps over a
 * fast limb. Where any capsule proxy moves more than SWEEP_STEP between two checks, the interval is
 * cut into sub-samples until none does; the first overlap found is the real first contact, and the
 * last sample before it the last moment without contact. Times are seconds, lengths metres.
 */
import { BODY_COUNT, BODY_FRAME_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import { capsuleProxies, deepestOverlap, worldSegments, type Proxies } from './proxies.ts';

/** Rate of the kinematic contact check, Hz (the paper's 30 fps). */
export const CONTACT_CHECK_RATE = 30;
/**
 * Largest motion of any proxy end point between two samples, metres: half the thinnest proxy's
 * radius (the hand's, 3 cm), so that no proxy can pass through another between samples.
 */
export const SWEEP_STEP = 0.015;
/** At most this many sub-samples per check interval (a 16 m/s limb at SWEEP_STEP). */
const MAX_SUBSAMPLES = 36;

/** Writes the body transforms (BODY_FRAME_STRIDE floats) of a character at time t into out. */
export type BodySource = (t: number, out: Float64Array) => void;
/**
 * A character for the sweep: its body transforms, or straight its proxies' world segments (6
 * floats a body, proxies.ts worldSegments) at time t into out, for a caller that keeps them.
 */
export type ContactSource = BodySource | { segments: (t: number, out: Float64Array) => void };

/** A first contact: the first sample with an overlap, and the last sample before it. */
export interface SweptContact {
  /** Time of the first sample that overlaps, seconds. */
  time: number;
  /** Time of the last sample before it (no overlap there, nor at any sample before), seconds. */
  freeTime: number;
  /** Which bodies touch (layout.ts indices) and how deep, metres. */
  attackerBody: number;
  recipientBody: number;
  depth: number;
}

/** Scratch for one sweep; a sweep allocates nothing per sample. */
class Sweep {
  readonly proxies: Proxies;
  readonly bodies = new Float64Array(BODY_FRAME_STRIDE);
  readonly segA = new Float64Array(6 * BODY_COUNT);
  readonly segB = new Float64Array(6 * BODY_COUNT);
  readonly prevA = new Float64Array(6 * BODY_COUNT);
  readonly prevB = new Float64Array(6 * BODY_COUNT);
  constructor(def: CharacterDefinition) {
    this.proxies = capsuleProxies(def);
  }
  sample(a: ContactSource, b: ContactSource, t: number): void {
    this.segments(a, t, this.segA);
    this.segments(b, t, this.segB);
  }
  private segments(src: ContactSource, t: number, out: Float64Array): void {
    if (typeof src !== 'function') return src.segments(t, out);
    src(t, this.bodies);
    worldSegments(this.proxies, this.bodies, 0, out);
  }
}

function largestMove(p: Float64Array, q: Float64Array): number {
  let m = 0;
  for (let i = 0; i < p.length; i += 3) m = Math.max(m, Math.hypot(q[i]! - p[i]!, q[i + 1]! - p[i + 1]!, q[i + 2]! - p[i + 2]!));
  return m;
}

const sweeps = new WeakMap<CharacterDefinition, Sweep>();

/**
 * The first contact between character A (the attacker) and character B in [t0, t1], checked at
 * CONTACT_CHECK_RATE and swept between checks; `accept` can turn down a contact (e.g. a body at
 * rest against the other), and the sweep then goes on. Null when nothing touches.
 */
export function sweptFirstContact(
  def: CharacterDefinition,
  a: ContactSource,
  b: ContactSource,
  t0: number,
  t1: number,
  accept: (c: SweptContact, t: number) => boolean = () => true,
): SweptContact | null {
  let s = sweeps.get(def);
  if (!s) sweeps.set(def, (s = new Sweep(def)));
  const dt = 1 / CONTACT_CHECK_RATE;
  s.sample(a, b, t0);
  let free = t0;
  const test = (t: number): SweptContact | null => {
    // Only a touch matters here (depth > 0): pairs that cannot touch are passed over.
    const o = deepestOverlap(s.proxies, s.segA, s.segB, 0xffff, 0);
    if (o.depth <= 0) return null;
    const c = { time: t, freeTime: free, attackerBody: o.a, recipientBody: o.b, depth: o.depth };
    return accept(c, t) ? c : null;
  };
  const first = test(t0);
  if (first) return first;
  for (let k = 1; t0 + (k - 1) * dt < t1; k++) {
    const tk = Math.min(t1, t0 + k * dt), tp = Math.min(t1, t0 + (k - 1) * dt);
    s.prevA.set(s.segA);
    s.prevB.set(s.segB);
    s.sample(a, b, tk);
    const move = Math.max(largestMove(s.prevA, s.segA), largestMove(s.prevB, s.segB));
    const n = Math.min(MAX_SUBSAMPLES, Math.max(1, Math.ceil(move / SWEEP_STEP)));
    for (let i = 1; i <= n; i++) {
      const t = i === n ? tk : tp + ((tk - tp) * i) / n;
      if (i < n) s.sample(a, b, t);
      else if (n > 1) s.sample(a, b, tk);
      const c = test(t);
      if (c) return c;
      free = t;
    }
    if (tk >= t1) break;
  }
  return null;
}
