/**
 * The Burst character's body layout: the one list of bodies, parents and array strides that the
 * physics, the motion library, the search and the page all read.
 *
 * Frames: Y up, right-handed (three.js). In the rest pose (every joint rotation the identity) the
 * character stands upright along +Y, faces +Z, and its left side points to +X. Every body frame is
 * then aligned with the world axes; a body frame's origin is the body's joint pivot (the pelvis's
 * origin is the root position).
 *
 * Quaternions are stored (x, y, z, w), as three.js stores them, everywhere in Burst's arrays.
 * Units: metres, seconds, radians.
 */

/** Bodies, in tree order: a parent always comes before its children. */
export const BODY_NAMES = [
  'pelvis',
  'abdomen',
  'chest',
  'head',
  'rightUpperArm',
  'rightForearm',
  'rightHand',
  'leftUpperArm',
  'leftForearm',
  'leftHand',
  'rightThigh',
  'rightShin',
  'rightFoot',
  'leftThigh',
  'leftShin',
  'leftFoot',
] as const;

export type BodyName = (typeof BODY_NAMES)[number];

export const BODY_COUNT = BODY_NAMES.length; // 16

/** Parent body of each body; -1 for the root (pelvis). */
export const BODY_PARENT: readonly number[] = [-1, 0, 1, 2, 2, 4, 5, 2, 7, 8, 0, 10, 11, 0, 13, 14];

/**
 * The joint that attaches body b (b >= 1) to its parent is joint b - 1. Every joint is a 3-DOF ball
 * joint; with the 6-DOF root this makes 15 * 3 + 6 = 51 degrees of freedom.
 */
export const JOINT_NAMES = [
  'waist',
  'back',
  'neck',
  'rightShoulder',
  'rightElbow',
  'rightWrist',
  'leftShoulder',
  'leftElbow',
  'leftWrist',
  'rightHip',
  'rightKnee',
  'rightAnkle',
  'leftHip',
  'leftKnee',
  'leftAnkle',
] as const;

export type JointName = (typeof JOINT_NAMES)[number];

export const JOINT_COUNT = JOINT_NAMES.length; // 15

/** The body each body maps to under a left-right mirror. */
export const MIRROR_BODY: readonly number[] = [0, 1, 2, 3, 7, 8, 9, 4, 5, 6, 13, 14, 15, 10, 11, 12];

/**
 * A pose, one frame of a clip: root position (3, world, metres), root rotation (4, world, x y z w),
 * then each joint's rotation (4, x y z w): the rotation of the child body's frame relative to its
 * parent's frame, joint j at POSE_JOINT_ROT + 4 * j.
 */
export const POSE_ROOT_POS = 0;
export const POSE_ROOT_ROT = 3;
export const POSE_JOINT_ROT = 7;
/** POSE_JOINT_ROT + 4 * JOINT_COUNT, written as the literal so that its type is 67 (tests/unit/public-api.test.ts checks the sum). */
export const POSE_STRIDE = 67;

/**
 * A body transform: world position of the body frame's origin (3, metres) then its world rotation
 * (4, x y z w). A frame of body transforms holds every body in BODY_NAMES order.
 */
export const BODY_STRIDE = 7;
/** BODY_STRIDE * BODY_COUNT, as a literal (checked like POSE_STRIDE). */
export const BODY_FRAME_STRIDE = 112;

/**
 * A pose's velocity: root linear velocity (3, world, m/s), root angular velocity (3, world, rad/s),
 * then each joint's angular velocity (3, rad/s), expressed in the child body's frame, relative to
 * the parent body.
 */
export const VEL_ROOT_LIN = 0;
export const VEL_ROOT_ANG = 3;
export const VEL_JOINT = 6;
/** VEL_JOINT + 3 * JOINT_COUNT, as a literal (checked like POSE_STRIDE). */
export const VEL_STRIDE = 51;

/** Bodies that can support the character on the ground (the paper's ground-support bodies). */
export const SUPPORT_BODIES: readonly number[] = [12, 15];
