// Internal types of Burst's physics module: a world of btMultiBody characters that we step
// ourselves (Featherstone's articulated-body algorithm plus our own contact forces), see bw_step.cpp.
#pragma once

#include <vector>

#include "LinearMath/btQuaternion.h"
#include "LinearMath/btMatrix3x3.h"
#include "LinearMath/btVector3.h"
#include "LinearMath/btAlignedObjectArray.h"

class btMultiBody;
class btCollisionObject;
class btCollisionShape;
class btDefaultCollisionConfiguration;
class btCollisionDispatcher;

namespace bw {

constexpr int kMaxBodies = 32;
constexpr int kMaxPoints = 8;      // ground contact points per body (a box's corners)
constexpr int kMaxCharacters = 8;  // per world

struct World;

struct BodyDef {
	int parent;
	btVector3 jointOffset;
	double mass;
	btVector3 com;
	btVector3 inertia;
	int shape;  // 0 capsule, 1 box
	btVector3 shapeCenter;
	int axis;  // capsule
	double radius, halfLength;  // capsule
	btVector3 halfExtents;  // box
	bool support;
};

// A ground contact point fixed on a body: a sphere of `radius` at `local` (relative to the COM, body frame).
struct GroundPoint {
	btVector3 local;
	double radius;
};

// The tangential spring anchor of one ground point (Coulomb stick-slip), part of the snapshot.
struct Anchor {
	double active, x, y, z;
};

// The root servo's target (bw_root_servo.cpp): a setting, not part of the snapshot.
struct RootServo {
	bool active = false;
	btVector3 pos, vel, omega;
	btQuaternion rot;
	double kp = 0, kv = 0, timeSet = 0;
};

struct Character {
	BT_DECLARE_ALIGNED_ALLOCATOR();
	World *world = nullptr;
	int handle = 0;
	int bodyCount = 0;
	BodyDef defs[kMaxBodies];
	btMultiBody *mb = nullptr;
	btAlignedObjectArray<btScalar> scratchR;
	btAlignedObjectArray<btVector3> scratchV;
	btAlignedObjectArray<btMatrix3x3> scratchM;

	// Kinematics of the current substep, world frame, per body (COM frames).
	btQuaternion rot[kMaxBodies];
	btMatrix3x3 R[kMaxBodies];
	btVector3 pos[kMaxBodies];  // COM
	btVector3 vel[kMaxBodies];  // COM velocity
	btVector3 omega[kMaxBodies];
	btVector3 aabbMin[kMaxBodies], aabbMax[kMaxBodies];
	btVector3 allMin, allMax;

	// Controller.
	double kp = 1000, kv = 60, maxTorque = 1e9;
	bool passive = false;
	int inertiaMode = 1;
	bool rootFixed = false;
	btQuaternion target[kMaxBodies];  // joint j (body j + 1) at index j
	btVector3 targetVel[kMaxBodies];  // joint j's target angular velocity, child frame (rad/s)
	double gainScale[kMaxBodies];
	btMatrix3x3 jointInertia[2][kMaxBodies];  // [mode][joint], child frame, about the pivot
	btVector3 torque[kMaxBodies];  // applied in the last substep (explicit plus implicit part)
	btVector3 tauExplicit[kMaxBodies], jointVelBefore[kMaxBodies];
	// Per joint: dt * B + dt^2 * K (B = kv I, K = kp I), row-major 3x3, read by the ABA hook
	// through the link's m_userPtr (see wasm/build.sh): the servo is integrated implicitly.
	btScalar implicitD[kMaxBodies][9];  // btScalar: the hook reads it as btScalar
	double implicitScale[kMaxBodies];
	// Per support body: the character's apparent inverse inertia at the body's centre of mass, 6x6
	// row-major over (linear x y z, angular x y z), J M^-1 J^T through the joints as the last
	// substep's articulated-body pass left them (NaN until computed since the state was set); any
	// point's inverse effective mass along any direction follows from it. See BW_W_CONTACT_MASS.
	double supportLambda[kMaxBodies][36];
	btAlignedObjectArray<btScalar> jac, jacAcc;
	// Substeps since it was computed (each character counts its own, so a pass's result does not
	// depend on what the world ran before it).
	double supportInvMassAge = 0;

	RootServo rootServo;

	// Self-collision (off by default): allowed body pairs, i < j. Never a body with its parent,
	// nor two bodies whose shapes come within 1 cm of each other in the rest pose.
	bool selfCollision = false;
	bool selfPairs[kMaxBodies][kMaxBodies];

	// Contacts.
	int pointCount[kMaxBodies];
	GroundPoint points[kMaxBodies][kMaxPoints];
	Anchor anchors[kMaxBodies][kMaxPoints];
	btCollisionShape *shapes[kMaxBodies];
	btCollisionObject *colliders[kMaxBodies];
	btVector3 shapeOffset[kMaxBodies];  // shape centre relative to the COM, body frame

	// External loads for the next step call: force and torque about the COM, world frame.
	btVector3 extForce[kMaxBodies], extTorque[kMaxBodies];
	btVector3 impForce[kMaxBodies], impTorque[kMaxBodies];  // impulse / dt, first substep only

	// Momentum balance of the current substep (bw_momentum.cpp): the external force and the
	// external torque about the world origin, summed over everything applied.
	btVector3 sumForce, sumTorque;
	btVector3 bodyForce[kMaxBodies], bodyTorque[kMaxBodies];  // this substep's, at the COMs
	bool inContact = false;  // a contact force acted in this substep: no projection
	double maxContactForce = 0;  // the largest contact force of the substep (for divergence reports)
	int maxContactBody = -1;
};

struct World {
	BT_DECLARE_ALIGNED_ALLOCATOR();
	int handle = 0;
	double params[32];
	double time = 0, substep = 0;
	Character *chars[kMaxCharacters];
	int charCount = 0;
	btDefaultCollisionConfiguration *config = nullptr;
	btCollisionDispatcher *dispatcher = nullptr;
	std::vector<double> contacts;
	bool diverged = false;
};

void world_init(World *w);
void world_free(World *w);
// Builds the multibody; defs already validated. Returns false with bw::error set on failure.
bool character_build(Character *c, World *w, const BodyDef *defs, int count);
void character_support_inverse_mass(Character *c);
double character_support_inverse_mass_at(const Character *c, int b, const btVector3 &r, const btVector3 &n);
void character_free(Character *c);
void character_set_state(Character *c, const double *pose, const double *vel);
void character_read_state(const Character *c, double *pose, double *vel);
void character_kinematics(Character *c);
void character_read_bodies(Character *c, double *out);
void character_apply_point_load(Character *c, int body, const btVector3 &point, const btVector3 &f, bool impulse);
// Adds gravity, external loads and PD torques; then ground contacts (bw_contact.cpp).
void character_add_forces(Character *c, bool firstSubstep, int substepIndex);
void character_ground_contacts(Character *c, int substepIndex);
// Every external force goes through here: f at the COM of body b plus a torque t, world frame;
// accumulated per body, then handed to the multibody once by character_flush_forces.
void character_add_wrench(Character *c, int b, const btVector3 &f, const btVector3 &t);
void character_flush_forces(Character *c);
// Linear momentum and angular momentum about the world origin, from the kinematics arrays.
void character_momentum(const Character *c, btVector3 &linear, btVector3 &angular);
// Adds one rigid twist to the whole character so that its momentum becomes (linear, angular);
// updates the kinematics arrays to match.
void character_project_momentum(Character *c, const btVector3 &linear, const btVector3 &angular);
// in: root pivot position (3), rotation (4), linear velocity (3), angular velocity (3); omega 0 = off.
void character_set_root_target(Character *c, const double *in, double omega, double zeta);
void character_root_servo(Character *c);
// After the multibody's velocities were advanced: the torques the servo actually applied.
void character_finish_torques(Character *c);
void characters_collide(Character *a, Character *b, int substepIndex);
// Returns 0, or BW_DIVERGED after filling the error.
int world_step(World *w, int substeps);
int world_snapshot_size(const World *w);
void world_snapshot(const World *w, double *out);
bool world_restore(World *w, const double *in);

void set_error(const char *fmt, ...);

}  // namespace bw
