/**
 * The motion module's public face for the page, workers and games: browser-safe (no node:fs).
 * Node-only helpers (reading and writing library files and directories, loading the shipped
 * library from disk, importing pybullet's DeepMimic folder) are in node-library.ts and
 * deepmimic-import.ts.
 */
export type { Clip, MotionLibrary } from './clip.ts';
export { computeBodyTransforms, centreOfMass, bodyTransformsOf } from './fk.ts';
export { clipDuration, interpolatePoses, samplePose, samplePoseVelocity, poseVelocity } from './sample.ts';
export { makeClip, mirrorClip, resampleClip, MIRRORED_SUFFIX, MIRROR_JOINT } from './clip-ops.ts';
export {
  parseLibrary, serializeLibrary, findClip, mergeLibraries, LIBRARY_MAGIC, LIBRARY_VERSION, LIBRARY_EXTENSION,
  type ParseOptions, type SerializeOptions,
} from './library-file.ts';
export { fetchLibrary, SHIPPED_LIBRARY_FILE, SHIPPED_LIBRARY_PUBLIC_PATH, SHIPPED_LIBRARY_URL } from './shipped.ts';
export { parseBvh, type Bvh, type BvhJoint, CHANNEL_NAMES } from './bvh-parse.ts';
export { BVH_PRESETS, chooseBvhMap, parseBvhMap, resolveBvhMap, REQUIRED_BODIES, type BvhMap } from './bvh-maps.ts';
export {
  bvhToClip, retargetBvh, detectBvhUnits, bvhRestPositions, bvhRestAlignment, BVH_UNITS,
  type BvhUnits, type RetargetOptions,
} from './bvh-retarget.ts';
export { writeBvh, type WriteBvhOptions } from './bvh-write.ts';
export { convertDeepMimicFrame, deepMimicToBurst, parseDeepMimic, DEEPMIMIC_FRAME_LENGTH } from './deepmimic.ts';
export * from './quat.ts';
