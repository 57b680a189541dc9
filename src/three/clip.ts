/**
 * A response on a rig over time: as a THREE.AnimationClip for the game's AnimationMixer, or played
 * frame by frame (ResponsePlayer). Both place the rig in world coordinates: the rig's ancestors
 * (the model's root) should stand still while the response plays.
 */
import { AnimationClip, LoopOnce, PropertyBinding, QuaternionKeyframeTrack, VectorKeyframeTrack, type AnimationAction, type AnimationMixer } from 'three';
import { POSE_STRIDE } from '../core/character/layout.ts';
import { interpolatePoses } from '../core/motion/sample.ts';
import type { ResponseResult } from '../core/response/types.ts';
import { BurstError } from '../core/errors.ts';
import type { BurstRig } from './rig.ts';

const E = 'Burst.Three';

export interface ClipOptions {
  /** The clip's name (default "burst-response"). */
  name?: string;
  /** The first frame to include (default 0: from the response's first frame, the impact of a game's own hit). */
  fromFrame?: number;
}

/** The point about which a result's horizontal travel is scaled: its first frame's root. */
export function resultAnchor(result: ResponseResult): [number, number] {
  return [result.recipient.poses[0]!, result.recipient.poses[2]!];
}

/**
 * The recipient's track of a response as an AnimationClip: a quaternion track for every driven
 * bone and a position track for the pelvis bone, one key per frame of the result (result.fps),
 * starting at time 0 at `fromFrame`. Track names are the bones' names, which the mixer resolves
 * under the model's root (e.g. `new AnimationMixer(gltf.scene)`).
 */
export function responseToClip(rig: BurstRig, result: ResponseResult, options: ClipOptions = {}): AnimationClip {
  const from = options.fromFrame ?? 0;
  const n = result.frameCount - from;
  if (!(Number.isInteger(from) && from >= 0 && n >= 1)) throw new BurstError(`${E}: fromFrame: expected a frame 0 to ${result.frameCount - 1}, got ${String(options.fromFrame)}`);
  for (const b of rig.driven) {
    if (PropertyBinding.sanitizeNodeName(b.name) !== b.name || b.name === '') {
      throw new BurstError(`${E}: bone "${b.name}": a name three's AnimationMixer cannot address (spaces, dots, colons, brackets or slashes); rename the bone, or play the response with ResponsePlayer`);
    }
  }
  const times = new Float32Array(n);
  const nb = rig.driven.length;
  const q = new Float32Array(n * 4 * nb);
  const p = new Float32Array(n * 3);
  const anchor = resultAnchor(result);
  const poses = result.recipient.poses;
  for (let k = 0; k < n; k++) {
    times[k] = k / result.fps;
    const { quaternions, pelvisPosition } = rig.solve(poses, (from + k) * POSE_STRIDE, anchor);
    for (let i = 0; i < nb; i++) {
      const o = (i * n + k) * 4;
      // Each key in the previous key's hemisphere: the mixer then interpolates along the short arc.
      let sign = 1;
      if (k > 0) {
        const po = o - 4;
        if (q[po]! * quaternions[4 * i]! + q[po + 1]! * quaternions[4 * i + 1]! + q[po + 2]! * quaternions[4 * i + 2]! + q[po + 3]! * quaternions[4 * i + 3]! < 0) sign = -1;
      }
      for (let c = 0; c < 4; c++) q[o + c] = sign * quaternions[4 * i + c]!;
    }
    p.set(pelvisPosition, 3 * k);
  }
  const tracks = rig.driven.map((b, i) => new QuaternionKeyframeTrack(`${b.name}.quaternion`, times, q.subarray(i * n * 4, (i + 1) * n * 4)));
  return new AnimationClip(options.name ?? 'burst-response', (n - 1) / result.fps, [...tracks, new VectorKeyframeTrack(`${rig.pelvisBone.name}.position`, times, p)]);
}

/**
 * Plays a response on the game's mixer: stops its other actions, then plays responseToClip's clip
 * once and holds its last frame (a LoopOnce action that is not clamped would drop the rig back to
 * its rest pose when it ends). Returns the action; the mixer's 'finished' event says when it ended.
 */
export function playResponse(mixer: AnimationMixer, rig: BurstRig, result: ResponseResult, options: ClipOptions = {}): AnimationAction {
  mixer.stopAllAction();
  const action = mixer.clipAction(responseToClip(rig, result, options)).setLoop(LoopOnce, 1);
  action.clampWhenFinished = true;
  return action.play();
}

/**
 * Plays a response on a rig frame by frame: update(dt) each frame; true while frames remain. The
 * pose between two of the result's frames is interpolated (slerp).
 */
export class ResponsePlayer {
  readonly rig: BurstRig;
  readonly result: ResponseResult;
  /** Seconds since the response's first frame. */
  time = 0;
  #pose = new Float32Array(POSE_STRIDE);
  #anchor: [number, number];

  constructor(rig: BurstRig, result: ResponseResult) {
    this.rig = rig;
    this.result = result;
    this.#anchor = resultAnchor(result);
    this.update(0);
  }

  /** The response's length, seconds. */
  get duration(): number {
    return (this.result.frameCount - 1) / this.result.fps;
  }

  /** Advances by dt seconds and poses the rig; returns false once the last frame is shown. */
  update(dt: number): boolean {
    this.time = Math.min(this.duration, Math.max(0, this.time + dt));
    const x = this.time * this.result.fps;
    const i = Math.min(this.result.frameCount - 1, Math.floor(x));
    const j = Math.min(this.result.frameCount - 1, i + 1);
    const poses = this.result.recipient.poses;
    interpolatePoses(poses, i * POSE_STRIDE, poses, j * POSE_STRIDE, x - i, this.#pose, 0);
    this.rig.applyPose(this.#pose, 0, this.#anchor);
    return this.time < this.duration;
  }
}
