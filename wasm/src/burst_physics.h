// Burst's physics module: a flat C API over integer handles, on top of Bullet's btMultiBody.
//
// Units: metres, seconds, radians, kilograms. Frames: Y up, right-handed (three.js). Quaternions
// are stored (x, y, z, w). Every array argument is a pointer to doubles that the caller owns and
// that must hold at least the documented count; the module never keeps a pointer it was given.
//
// Every function that can fail returns a negative status (or a 0 handle) and leaves a message in
// bw_last_error() that names the function, the field and the value; nothing already built is lost.
// Handles are generational: a handle used after its destroy is refused with a clear error.
#pragma once

#ifdef __cplusplus
extern "C" {
#endif

enum {
	BW_OK = 0,
	BW_ERROR = -1,     // bad input or bad handle: read bw_last_error()
	BW_DIVERGED = -2,  // the step stopped: NaN or a speed past the world's bounds
};

// Body definition: BW_BODY_STRIDE doubles per body, bodies in tree order (parent first).
enum {
	BW_BODY_PARENT = 0,        // parent index, -1 for body 0 (the root), else 0 <= parent < index
	BW_BODY_JOINT_OFFSET = 1,  // 3: this body's pivot in the parent's body frame (rest pose)
	BW_BODY_MASS = 4,          // kg, > 0
	BW_BODY_COM = 5,           // 3: centre of mass in the body frame (origin = pivot)
	BW_BODY_INERTIA = 8,       // 3: principal moments about the COM along the body axes, each > 0
	BW_BODY_SHAPE = 11,        // 0 capsule, 1 box
	BW_BODY_SHAPE_CENTER = 12, // 3: shape centre in the body frame
	BW_BODY_SHAPE_A = 15,      // capsule: axis (0 x, 1 y, 2 z); box: half extent x
	BW_BODY_SHAPE_B = 16,      // capsule: radius;               box: half extent y
	BW_BODY_SHAPE_C = 17,      // capsule: half length of the cylinder; box: half extent z
	BW_BODY_FLAGS = 18,        // bit 0: support body (a foot: penalty contact with spin friction)
	BW_BODY_STRIDE = 20,
};

// World parameters (bw_world_set_param / bw_world_get_param).
enum {
	BW_W_GRAVITY_X = 0, BW_W_GRAVITY_Y, BW_W_GRAVITY_Z, // m/s^2, default (0, -9.81, 0)
	BW_W_DT,                 // s, in (0, 0.05], default 0.0005
	BW_W_GROUND_Y,           // height of the ground plane (normal +Y), m, default 0
	BW_W_GROUND_ENABLED,     // 1 or 0, default 1
	BW_W_FRICTION,           // Coulomb coefficient against the ground, default 1.0
	BW_W_FOOT_STIFFNESS,     // support bodies: N/m per contact point, default 3e5
	BW_W_FOOT_DAMPING,       // support bodies: N s/m per contact point, default 600
	BW_W_FOOT_SPIN_DAMPING,  // support bodies: N m s/rad against spin about the normal, default 2
	BW_W_FOOT_SPIN_RADIUS,   // m: spin friction is capped at friction * normal force * radius, default 0.05
	BW_W_BODY_STIFFNESS,     // other bodies on the ground: N/m per point, default 1e7 (capped per body, see bw_contact.cpp)
	BW_W_BODY_DAMPING,       // other bodies on the ground: N s/m per point, default 3000
	BW_W_CHAR_STIFFNESS,     // character against character: N/m per point, default 5e4
	BW_W_CHAR_DAMPING,       // character against character: N s/m per point, default 300
	BW_W_CHAR_FRICTION,      // character against character Coulomb coefficient, default 0.5
	BW_W_MAX_LINEAR_SPEED,   // m/s: a body faster than this is divergence, default 100
	BW_W_MAX_ANGULAR_SPEED,  // rad/s: a body or joint faster than this is divergence, default 500
	BW_W_RECORD_CONTACTS,    // 1 or 0, default 1
	BW_W_TIME,               // read only: simulated seconds since creation or the last restore
	BW_W_TANGENT_RATIO,      // ground friction springs: tangential stiffness and damping / normal, default 0.3
	BW_W_MOMENTUM_PROJECTION,  // 1: exact momentum balance in flight (bw_momentum.cpp), 0: off; default 1
	BW_W_CONTACT_MASS,       // the mass a foot's ground contact is integrated against: 0 the foot's own (default), 1 the character's through its joints (bw_contact.cpp)
	BW_W_PARAM_COUNT
};

// Character parameters (bw_character_set_param / bw_character_get_param).
enum {
	BW_C_KP = 0,        // s^-2, >= 0, default 1000
	BW_C_KV,            // s^-1, >= 0, default 60
	BW_C_PASSIVE,       // 1: no joint torques (a ragdoll); 0: PD servo on, default 0
	BW_C_INERTIA_MODE,  // 0: the child body's inertia about the pivot; 1: the whole outboard subtree (default)
	BW_C_ROOT_FIXED,    // 1: the root is held where it is (velocity zeroed); default 0
	BW_C_MAX_TORQUE,    // N m: each joint torque's magnitude is clamped to this, default 1e9
	BW_C_SELF_COLLISION,  // 1: its bodies collide with each other (never with the parent, nor pairs
	                      // within 1 cm in the rest pose), as character contacts; default 0
	BW_C_PARAM_COUNT
};

// Contact records (bw_world_contacts): BW_CONTACT_STRIDE doubles each.
enum {
	BW_CT_SUBSTEP = 0,   // index of the substep within the last bw_world_step call
	BW_CT_KIND,          // 0 ground, 1 character against character, 2 self-collision
	BW_CT_CHAR_A,        // handle of character A
	BW_CT_BODY_A,        // body index in A
	BW_CT_CHAR_B,        // handle of character B (0 for the ground)
	BW_CT_BODY_B,        // body index in B (-1 for the ground)
	BW_CT_POINT = 6,     // 3: world point (ground: the centre of pressure of the body's points)
	BW_CT_NORMAL = 9,    // 3: unit normal, pointing from B (or the ground) into A
	BW_CT_NORMAL_IMPULSE = 12, // N s: normal force times dt, >= 0
	BW_CT_IMPULSE = 13,  // 3: total impulse on A (normal plus friction), N s, world
	BW_CONTACT_STRIDE = 16,
};

int bw_version(void);
// The message of the last failed call; valid until the next failing call.
const char *bw_last_error(void);
// Bytes of the wasm heap in use (for leak checks).
double bw_heap_used(void);
void *bw_malloc(int bytes);
void bw_free(void *ptr);

int bw_world_create(void);  // a handle > 0, or 0 on failure
int bw_world_destroy(int world);  // also destroys the world's characters
int bw_world_set_param(int world, int param, double value);
double bw_world_get_param(int world, int param);  // NaN on a bad handle or param
// Advances `substeps` fixed steps. Returns the substeps done (== substeps) or BW_DIVERGED / BW_ERROR.
int bw_world_step(int world, int substeps);
// Contact records of the last step call; the pointer stays valid until the next step or destroy.
int bw_world_contact_count(int world);
const double *bw_world_contacts(int world);
// Snapshot of the world's dynamic state (time, every body's position and velocity, friction
// anchors, pending loads); not its parameters, gains or targets. Size in doubles.
int bw_world_snapshot_size(int world);
int bw_world_snapshot(int world, double *out);
int bw_world_restore(int world, const double *in);

// Builds a character from bodyCount * BW_BODY_STRIDE doubles. Rest pose: every joint identity.
int bw_character_create(int world, const double *bodies, int bodyCount);
int bw_character_destroy(int character);
int bw_character_body_count(int character);
int bw_character_set_param(int character, int param, double value);
double bw_character_get_param(int character, int param);
// pose: 7 + 4 * (bodyCount - 1): root pivot position, root rotation, joint rotations (child
// relative to parent). vel (may be null = zero): 6 + 3 * (bodyCount - 1): root pivot linear
// velocity (world), root angular velocity (world), joint angular velocities (child frame).
int bw_character_set_state(int character, const double *pose, const double *vel);
int bw_character_read_state(int character, double *pose, double *vel);
// 7 doubles per body: world position of the body frame's origin (its pivot), world rotation.
int bw_character_read_bodies(int character, double *out);
// 4 * (bodyCount - 1) doubles: target rotation of each joint, child relative to parent.
int bw_character_set_targets(int character, const double *quats);
// 3 * (bodyCount - 1) doubles: each joint's target angular velocity, child frame, rad/s (default 0):
// the PD damps the difference from it, so a joint that follows a moving target does not lag it.
int bw_character_set_target_velocities(int character, const double *velocities);
// bodyCount - 1 doubles >= 0: a factor on each joint's gains (default 1).
int bw_character_set_gain_scales(int character, const double *scales);
// 3 * (bodyCount - 1) doubles: the torque each joint applied to its child in the last substep, child frame, N m.
int bw_character_read_torques(int character, double *out);
// The root servo (for a character that follows motion capture): target = root pivot position (3),
// rotation (4), linear velocity (3), angular velocity (3), world; omega (rad/s, 0 turns it off) and
// zeta set the gains. Applied every substep as a rigid acceleration field over all bodies; the
// target moves on at its velocities until the next call. A setting: not in the snapshot.
int bw_character_set_root_target(int character, const double *target, double omega, double zeta);
// Loads on body `body` at a world point: pointAndVector = (px, py, pz, vx, vy, vz).
// An impulse (N s) is applied during the first substep of the next step call; a force (N) during
// every substep of the next step call. Both are then cleared.
int bw_character_apply_impulse(int character, int body, const double *pointAndVector);
int bw_character_apply_force(int character, int body, const double *pointAndVector);

#ifdef __cplusplus
}
#endif
