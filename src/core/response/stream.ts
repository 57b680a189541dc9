/**
 * Frames as they become final (respond(scenario, { onFrames })): a game starts playing a strike's
 * response long before the whole result is computed.
 *
 * What is final when. Of a strike's frames, those before the impact (the scene's two clips, up to
 * the burst's start) depend on the scenario alone: they are known once the scene is placed, before
 * simulation 1 starts. The last GROUND_TENT of them are not final yet: keepAboveGround (assemble.ts)
 * lifts every frame within its tent of a frame that sinks, and the transition's frames come within
 * it. Every frame from the impact on depends on the search's match: simulation 2 tracks the found
 * clip after the delay, the final blend slerps toward it once the blow is over (contactHold), and
 * the feet locks and steps and the move out of the attacker change frames from the first, so the
 * reaction delay's frames are no more final before the search than the rest. They come, with the rest, in the second and last
 * delivery, when the response is done (just before its Promise resolves).
 *
 * A game's own hit (respondToImpulse) starts at the impact: by default it delivers once. With
 * options.impulseLead its first frames, up to the reaction delay's, stay simulation 2's own
 * (burst.ts leadFrames and leadPoses): the controller tracks the previous motion until the delay is
 * over, so they do not depend on the match, and they come in a first delivery as soon as
 * simulation 2's head has them (while the search runs, in the page's workers), the rest with the
 * result.
 *
 * So a strike delivers twice (once when it has fewer than GROUND_TENT frames before the impact or
 * no contact at all), a game's own hit once, or twice with impulseLead. The deliveries
 * concatenated are the result's tracks bit for bit (placed by `place` like them).
 */
import { POSE_STRIDE } from '../character/layout.ts';
import type { CharacterDefinition } from '../character/types.ts';
import { keepAboveGround } from './assemble.ts';
import type { BeforeFrames } from './pipeline.ts';
import { placePose, type Placement } from './placement.ts';
import { RECORD_RATE } from './rates.ts';
import { SEGMENT, type ResponseResult } from './types.ts';

/** Frames of a response delivered to onFrames: frames `from` to `from + count - 1` of the result's tracks. */
export interface FramesChunk {
  /** The first frame's index in the result's tracks. */
  from: number;
  count: number;
  /** Frames per second (the result's fps). */
  fps: number;
  /** count poses (POSE_STRIDE floats each) of the recipient and of the attacker (none for a game's own hit). */
  recipient: Float32Array;
  attacker: Float32Array;
  /** The recipient's segment of each frame (SEGMENT). */
  segment: Uint8Array;
  /** True on the last delivery: the result is complete with it. */
  last: boolean;
}

/** Listener for a response's frames (RespondOptions.onFrames). */
export type FramesListener = (chunk: FramesChunk) => void;

/** keepAboveGround's tent (assemble.ts, its default reach), frames: the frames before the impact within it of the impact are not final before the blend. */
export const GROUND_TENT = 8;

/** One response's deliveries: the frames before the impact (before), then the rest (finish). */
export class FrameStream {
  #listener: FramesListener;
  #signal: AbortSignal | undefined;
  #sent = 0;

  constructor(listener: FramesListener, signal?: AbortSignal) {
    this.#listener = listener;
    this.#signal = signal;
  }

  #deliver(chunk: FramesChunk): void {
    // An aborted call's caller has already heard its rejection: nothing more reaches it.
    if (this.#signal?.aborted) return;
    this.#sent = chunk.from + chunk.count;
    this.#listener(chunk);
  }

  /** The frames before the impact that no later step changes: computeResponse's onBefore. */
  before(def: CharacterDefinition, frames: BeforeFrames, place: Placement | undefined): void {
    const n = frames.recipient.length / POSE_STRIDE;
    const count = n - GROUND_TENT;
    if (count <= 0) return;
    // What the pipeline does to the whole tracks at the end, done to these frames alone: the same
    // values for every frame whose tent lies within them.
    const final = (poses: Float32Array) => {
      const p = poses.slice();
      keepAboveGround(def, p);
      const out = p.slice(0, count * POSE_STRIDE);
      if (place) for (let o = 0; o < out.length; o += POSE_STRIDE) placePose(place, out, o);
      return out;
    };
    this.#deliver({
      from: 0, count, fps: frames.fps, recipient: final(frames.recipient), attacker: final(frames.attacker),
      segment: new Uint8Array(count).fill(SEGMENT.Before), last: false,
    });
  }

  /** A game's hit's first frames, simulation 2's own (burst.ts leadFrames): computeImpulseResponse's onLead. */
  lead(recipient: Float32Array): void {
    const count = recipient.length / POSE_STRIDE;
    if (this.#sent !== 0 || count === 0) return;
    this.#deliver({ from: 0, count, fps: RECORD_RATE, recipient, attacker: new Float32Array(0), segment: new Uint8Array(count).fill(SEGMENT.Transition), last: false });
  }

  /** The frames not delivered yet, from the finished (and placed) result. */
  finish(r: ResponseResult): void {
    const from = this.#sent, count = r.frameCount - from;
    const part = (poses: Float32Array) => poses.slice(Math.min(poses.length, from * POSE_STRIDE), Math.min(poses.length, r.frameCount * POSE_STRIDE));
    this.#deliver({
      from, count, fps: r.fps, recipient: part(r.recipient.poses), attacker: part(r.attacker.poses),
      segment: r.recipient.segment.slice(from, r.frameCount), last: true,
    });
  }
}
