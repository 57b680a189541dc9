/**
 * Numbers shared with the wasm module's C header (wasm/src/burst_physics.h). Keep in step with it;
 * tests/wasm checks the ones the module can report.
 */

/** Status codes returned by the C API. */
export const BW_OK = 0;
export const BW_ERROR = -1;
export const BW_DIVERGED = -2;

/** A body definition as passed to bw_character_create: BODY_DEF_STRIDE doubles per body. */
export const BODY_DEF_PARENT = 0;
export const BODY_DEF_JOINT_OFFSET = 1;
export const BODY_DEF_MASS = 4;
export const BODY_DEF_COM = 5;
export const BODY_DEF_INERTIA = 8;
export const BODY_DEF_SHAPE = 11;
export const BODY_DEF_SHAPE_CENTER = 12;
export const BODY_DEF_SHAPE_A = 15;
export const BODY_DEF_SHAPE_B = 16;
export const BODY_DEF_SHAPE_C = 17;
export const BODY_DEF_FLAGS = 18;
export const BODY_DEF_STRIDE = 20;
export const BODY_FLAG_SUPPORT = 1;
export const MAX_BODIES = 32;

/** World parameter ids (bw_world_set_param). */
export const W = {
  gravityX: 0,
  gravityY: 1,
  gravityZ: 2,
  dt: 3,
  groundY: 4,
  groundEnabled: 5,
  friction: 6,
  footStiffness: 7,
  footDamping: 8,
  footSpinDamping: 9,
  footSpinRadius: 10,
  bodyStiffness: 11,
  bodyDamping: 12,
  characterStiffness: 13,
  characterDamping: 14,
  characterFriction: 15,
  maxLinearSpeed: 16,
  maxAngularSpeed: 17,
  recordContacts: 18,
  time: 19,
  tangentRatio: 20,
  momentumProjection: 21,
  contactMass: 22,
} as const;

/** Character parameter ids (bw_character_set_param). */
export const C = {
  kp: 0,
  kv: 1,
  passive: 2,
  inertiaMode: 3,
  rootFixed: 4,
  maxTorque: 5,
  selfCollision: 6,
} as const;

/**
 * A contact record, CONTACT_STRIDE doubles (World.contacts): substep index within the last step
 * call; kind (CONTACT_GROUND, CONTACT_CHARACTER or CONTACT_SELF); character A's handle and body; character B's
 * handle and body (0 and -1 for the ground); the world point (m; for the ground, the centre of
 * pressure of the body's contact points); the unit normal from B (or the ground) into A; the
 * normal impulse (N s, >= 0); the total impulse on A (3, N s, world; B gets the opposite).
 */
export const CONTACT_SUBSTEP = 0;
export const CONTACT_KIND = 1;
export const CONTACT_CHAR_A = 2;
export const CONTACT_BODY_A = 3;
export const CONTACT_CHAR_B = 4;
export const CONTACT_BODY_B = 5;
export const CONTACT_POINT = 6;
export const CONTACT_NORMAL = 9;
export const CONTACT_NORMAL_IMPULSE = 12;
export const CONTACT_IMPULSE = 13;
export const CONTACT_STRIDE = 16;
export const CONTACT_GROUND = 0;
export const CONTACT_CHARACTER = 1;
/** A self-collision: character A and B are the same character. */
export const CONTACT_SELF = 2;
