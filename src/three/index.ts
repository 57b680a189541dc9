/**
 * burst/three: Burst's responses on three.js rigs (three is a peer dependency of this entry only).
 *
 *   const rig = new BurstRig(gltf.scene);                       // Mixamo, CMU, Biovision, Unreal names
 *   const result = await responder.respondToImpulse(rig.impulse({ body: 'chest', point, impulse, clip: 'humanoid3d_walk', time: 0 }));
 *   playResponse(mixer, rig, result);                           // or responseToClip(rig, result): an AnimationClip
 *
 * Frames: three.js world (Y up, right-handed) is Burst's world; metres, seconds, radians.
 */
export { BurstRig, type RigHit, type RigOptions } from './rig.ts';
export { playResponse, responseToClip, ResponsePlayer, resultAnchor, type ClipOptions } from './clip.ts';
export { CapsuleMan } from './capsules.ts';
export { clipsFromAnimations, type AnimationImportOptions } from './import.ts';
export { BVH_PRESETS as RIG_PRESETS, type BvhMap as RigMap } from '../core/motion/bvh-maps.ts';
