/**
 * glTF (and any three.js) animations as Burst clips: each AnimationClip is played on its rig by
 * three's own AnimationMixer, sampled at a fixed rate, and read back through a BurstRig (the same
 * name map and rest alignment as everywhere in burst/three; the root's travel scaled by Burst's
 * leg length over the rig's, as BVH import does). The clips then join a library like any other
 * (mergeLibraries, mirrorClip, serializeLibrary).
 *
 *   const gltf = await new GLTFLoader().loadAsync('hero.glb');
 *   const clips = clipsFromAnimations(gltf.scene, gltf.animations);
 */
import { AnimationMixer, LoopOnce, type AnimationClip, type Object3D } from 'three';
import { POSE_STRIDE } from '../core/character/layout.ts';
import type { Clip } from '../core/motion/clip.ts';
import { makeClip } from '../core/motion/clip-ops.ts';
import { BurstError } from '../core/errors.ts';
import { BurstRig, type RigOptions } from './rig.ts';

export interface AnimationImportOptions extends RigOptions {
  /** Sampling rate of the clips, frames per second (default 30). */
  fps?: number;
  /** Clip names: default the animation's own name; `prefix` goes before each (e.g. "hero/"). */
  prefix?: string;
  /** Where the clips came from, for Clip.source (default "three.js animation NAME"). */
  source?: string;
}

/**
 * Burst clips of `animations` played on the rig under `root` (e.g. gltf.scene and gltf.animations).
 * The rest pose defaults to the skeleton's bind pose (rest "bind"); the bones are left in the last
 * frame of the last animation. Throws `Burst.Three: ...` for a rig Burst cannot map and for an
 * animation shorter than two frames.
 */
export function clipsFromAnimations(root: Object3D, animations: readonly AnimationClip[], options: AnimationImportOptions = {}): Clip[] {
  const fps = options.fps ?? 30;
  if (!(fps > 0 && Number.isFinite(fps))) throw new BurstError(`Burst.Three: fps: expected a positive number, got ${String(options.fps)}`);
  let rig: BurstRig;
  try {
    rig = new BurstRig(root, { ...options, rest: options.rest ?? 'bind' });
  } catch (e) {
    // A rig without a SkinnedMesh has no bind pose: its bones as they stand are the rest.
    if (options.rest === undefined && /rest "bind" needs/.test((e as Error).message)) rig = new BurstRig(root, { ...options, rest: 'current' });
    else throw e;
  }
  const mixer = new AnimationMixer(root);
  const out: Clip[] = [];
  for (const anim of animations) {
    const n = Math.floor(anim.duration * fps + 1e-6) + 1;
    if (n < 2) throw new BurstError(`Burst.Three: animation "${anim.name}": ${anim.duration.toFixed(3)} s is shorter than two frames at ${fps} fps`);
    // Played once and held: a repeating action would wrap its last frame back to its first.
    const action = mixer.clipAction(anim).setLoop(LoopOnce, 1);
    action.clampWhenFinished = true;
    action.play();
    const poses = new Float32Array(n * POSE_STRIDE);
    for (let k = 0; k < n; k++) {
      mixer.setTime(Math.min(anim.duration, k / fps));
      root.updateMatrixWorld(true);
      const o = k * POSE_STRIDE;
      rig.readPose(poses, o);
      // readPose scales the height only (the rig stands where it is); a clip's whole travel scales.
      poses[o] = poses[o]! / rig.scale;
      poses[o + 2] = poses[o + 2]! / rig.scale;
      // Each quaternion in the previous frame's hemisphere (smooth for interpolation).
      for (let q = 3; k > 0 && q < POSE_STRIDE; q += 4) {
        const p = o - POSE_STRIDE + q;
        if (poses[p]! * poses[o + q]! + poses[p + 1]! * poses[o + q + 1]! + poses[p + 2]! * poses[o + q + 2]! + poses[p + 3]! * poses[o + q + 3]! < 0) {
          for (let c = 0; c < 4; c++) poses[o + q + c] = -poses[o + q + c]!;
        }
      }
    }
    action.stop();
    mixer.uncacheAction(anim);
    const name = (options.prefix ?? '') + (anim.name || `animation ${out.length + 1}`);
    out.push(makeClip(name, fps, poses, { source: options.source ?? `three.js animation ${anim.name}`, def: rig.character }));
  }
  mixer.uncacheRoot(root);
  return out;
}
