/**
 * 'burst/advanced': the parts of Burst a game rarely needs, for tools, tests and engines of their
 * own. The main entry ('burst', index.ts) holds the responder, its results, the layout that reads
 * them and the motion library; this one holds the rest: the physics module (Physics, World,
 * Character), the full body layout (parents, mirror map, velocity offsets), forward kinematics and
 * clip helpers, quaternion arithmetic on flat arrays, the library file's format constants, the BVH
 * maps and retargeting steps, BVH writing and the DeepMimic converter.
 *
 * Nothing here is exported by the main entry as well; import both when you need both. The list of
 * names is held by tests/unit/public-api.test.ts.
 */

// The character: the rest of the layout and of the humanoid.
export {
  BODY_COUNT, BODY_PARENT, JOINT_COUNT, MIRROR_BODY, SUPPORT_BODIES, VEL_ROOT_LIN, VEL_ROOT_ANG, VEL_JOINT,
} from './core/character/layout.ts';
export { HUMANOID_STANDING_ROOT_HEIGHT } from './core/character/humanoid.ts';
export { FELL_PELVIS_HEIGHT } from './core/response/types.ts';

// Motion: kinematics, sampling, clip operations.
export { centreOfMass, bodyTransformsOf } from './core/motion/fk.ts';
export { clipDuration, interpolatePoses, samplePoseVelocity, poseVelocity } from './core/motion/sample.ts';
export { makeClip, mirrorClip, resampleClip, MIRRORED_SUFFIX, MIRROR_JOINT } from './core/motion/clip-ops.ts';
export * from './core/motion/quat.ts';

// The library file and the shipped library's paths.
export { serializeLibrary, findClip, LIBRARY_MAGIC, LIBRARY_VERSION, LIBRARY_EXTENSION, type SerializeOptions } from './core/motion/library-file.ts';
export { SHIPPED_LIBRARY_FILE, SHIPPED_LIBRARY_PUBLIC_PATH, SHIPPED_LIBRARY_URL } from './core/motion/shipped.ts';

// BVH: maps, retargeting steps, writing; DeepMimic.
export { CHANNEL_NAMES } from './core/motion/bvh-parse.ts';
export { BVH_PRESETS, chooseBvhMap, parseBvhMap, resolveBvhMap, REQUIRED_BODIES } from './core/motion/bvh-maps.ts';
export { bvhToClip, detectBvhUnits, bvhRestPositions, bvhRestAlignment, BVH_UNITS } from './core/motion/bvh-retarget.ts';
export { writeBvh, type WriteBvhOptions } from './core/motion/bvh-write.ts';
export { convertDeepMimicFrame, deepMimicToBurst, parseDeepMimic, DEEPMIMIC_FRAME_LENGTH } from './core/motion/deepmimic.ts';

// The physics module (Bullet btMultiBody in WebAssembly).
export { loadPhysics, Physics, World, Character } from './core/physics/index.ts';
export type { WorldOptions, StepResult, AddCharacterOptions, ContactOptions, CharacterOptions } from './core/physics/index.ts';
