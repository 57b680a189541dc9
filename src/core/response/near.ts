/**
 * Whether a pass's two characters could touch within the next control tick: the test that lets a
 * pass (passes.ts) take coarse steps while the attacker stands apart, and fine steps whenever a
 * body of either comes near the other. The small step is for the contact; between the blows and
 * after them it only costs.
 */
import { BODY_COUNT, BODY_FRAME_STRIDE, BODY_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import type { Character } from '../physics/character.ts';
import { capsuleProxies, deepestOverlap, worldSegments, type Proxies } from './proxies.ts';

/**
 * The gap (metres) the capsule proxies must keep besides the ground each side can cover in a
 * tick: a box's corners stand out of its proxy capsule by up to 2 cm (the feet), and a body's
 * surface can move faster than its frame's origin, which the speeds below are measured at.
 */
export const NEAR_SLACK = 0.05;
/**
 * How many ticks of each character's fastest body the gap must hold besides NEAR_SLACK (checked
 * every tick, so twice the motion at the last tick's speed). Measured on the quality grid (with
 * options.ts coarseAfter 0), 2 against 3: the respond grid's substeps 2,844 -> 2,761 a response,
 * footSkate fails 10 -> 8, strength 7 -> 8, delay 9 -> 8, friction 32 both; the reactions' hard
 * hits within 60 degrees of the blow 15 -> 16.
 */
export const NEAR_TICKS = 2;

/** Tracks two characters' bodies tick by tick; near() says whether they could touch within the next. */
export class Nearness {
  readonly #proxies: Proxies;
  readonly #bodies = [new Float64Array(BODY_FRAME_STRIDE), new Float64Array(BODY_FRAME_STRIDE)];
  readonly #before = [new Float64Array(BODY_FRAME_STRIDE), new Float64Array(BODY_FRAME_STRIDE)];
  readonly #seg = [new Float64Array(6 * BODY_COUNT), new Float64Array(6 * BODY_COUNT)];
  #seen = false;

  constructor(def: CharacterDefinition, proxies?: Proxies) {
    this.#proxies = proxies ?? capsuleProxies(def);
  }

  /** An independent copy, in the same state (a kept pass head's, passes.ts PassHead). */
  clone(def: CharacterDefinition): Nearness {
    const c = new Nearness(def, this.#proxies);
    for (let k = 0; k < 2; k++) {
      c.#bodies[k]!.set(this.#bodies[k]!);
      c.#before[k]!.set(this.#before[k]!);
      c.#seg[k]!.set(this.#seg[k]!);
    }
    c.#seen = this.#seen;
    return c;
  }

  /**
   * Reads both characters (once a tick, at its start) and returns true unless every pair of
   * their bodies' proxies is farther apart than NEAR_SLACK plus NEAR_TICKS ticks of the two
   * characters' fastest bodies over the last tick. The first call, with no last tick, says near.
   */
  near(a: Character, b: Character): boolean {
    const reach = NEAR_SLACK + NEAR_TICKS * (this.#read(a, 0) + this.#read(b, 1));
    const seen = this.#seen;
    this.#seen = true;
    if (!seen) return true;
    // Depth above -reach: some pair of proxies is within reach of touching.
    return deepestOverlap(this.#proxies, this.#seg[0]!, this.#seg[1]!, 0xffff, -reach).depth > -reach;
  }

  /** Reads character `c` into slot k; returns how far its fastest body frame moved since the last read, metres. */
  #read(c: Character, k: number): number {
    const now = this.#bodies[k]!, before = this.#before[k]!;
    before.set(now);
    c.readBodies(now);
    worldSegments(this.#proxies, now, 0, this.#seg[k]!);
    let fastest = 0;
    for (let i = 0; i < BODY_COUNT; i++) {
      const o = i * BODY_STRIDE;
      const x = now[o]! - before[o]!, y = now[o + 1]! - before[o + 1]!, z = now[o + 2]! - before[o + 2]!;
      fastest = Math.max(fastest, x * x + y * y + z * z);
    }
    return Math.sqrt(fastest);
  }
}
