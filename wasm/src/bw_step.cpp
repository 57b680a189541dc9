// The world's fixed step, its divergence check and its snapshot.
//
// A substep: kinematics of every character (FK, body velocities, bounding boxes) from the state at
// the start of the substep; then every force (gravity, loads, PD torques, ground contacts,
// character-character contacts); then each multibody advances by Featherstone's articulated-body
// algorithm (velocities, semi-implicit Euler) and its positions with the new velocities.
// btMultiBodyDynamicsWorld is not used: its constraint solver and broadphase cost more than the
// whole step we need.
#include <cmath>
#include <cstring>

#include "BulletCollision/CollisionDispatch/btCollisionDispatcher.h"
#include "BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h"
#include "BulletDynamics/Featherstone/btMultiBody.h"
#include "burst_physics.h"
#include "bw_world.h"

namespace bw {

// How often the support bodies' articulated inverse masses are computed again (BW_W_CONTACT_MASS), s.
static const double kContactMassPeriod = 0.016;

void world_init(World *w) {
	for (int i = 0; i < 32; i++) w->params[i] = 0;
	double *P = w->params;
	P[BW_W_GRAVITY_Y] = -9.81;
	P[BW_W_DT] = 0.0005;
	P[BW_W_GROUND_ENABLED] = 1;
	P[BW_W_FRICTION] = 1.0;
	P[BW_W_FOOT_STIFFNESS] = 3e5;
	P[BW_W_FOOT_DAMPING] = 600;
	P[BW_W_FOOT_SPIN_DAMPING] = 2;
	P[BW_W_FOOT_SPIN_RADIUS] = 0.05;
	P[BW_W_BODY_STIFFNESS] = 1e7;
	P[BW_W_BODY_DAMPING] = 3000;
	P[BW_W_CHAR_STIFFNESS] = 5e4;
	P[BW_W_CHAR_DAMPING] = 300;
	P[BW_W_CHAR_FRICTION] = 0.5;
	P[BW_W_MAX_LINEAR_SPEED] = 100;
	P[BW_W_MAX_ANGULAR_SPEED] = 500;
	P[BW_W_RECORD_CONTACTS] = 1;
	P[BW_W_TANGENT_RATIO] = 0.3;
	P[BW_W_MOMENTUM_PROJECTION] = 1;
	// Small pools: we run one narrowphase pair at a time (the defaults hold 4096 of each, ~3 MB).
	btDefaultCollisionConstructionInfo info;
	info.m_defaultMaxPersistentManifoldPoolSize = 16;
	info.m_defaultMaxCollisionAlgorithmPoolSize = 16;
	w->config = new btDefaultCollisionConfiguration(info);
	w->dispatcher = new btCollisionDispatcher(w->config);
	w->contacts.reserve(BW_CONTACT_STRIDE * 1024);
}

void world_free(World *w) {
	delete w->dispatcher;
	delete w->config;
	w->dispatcher = nullptr;
	w->config = nullptr;
}

static bool finite(double v) { return std::isfinite(v); }

// Returns true if the character's state is finite and within the world's speed bounds.
static bool check_character(World *w, Character *c, int substep) {
	const btMultiBody *mb = c->mb;
	const double maxLin = w->params[BW_W_MAX_LINEAR_SPEED], maxAng = w->params[BW_W_MAX_ANGULAR_SPEED];
	btVector3 bp = mb->getBasePos();
	if (!finite(bp.x()) || !finite(bp.y()) || !finite(bp.z())) {
		set_error("bw_world_step: substep %d: character %d: root position is not finite (%g, %g, %g)", substep,
		          c->handle, bp.x(), bp.y(), bp.z());
		return false;
	}
	double lin = mb->getBaseVel().length();
	if (!(lin <= maxLin)) {
		set_error("bw_world_step: substep %d: character %d: root speed %g m/s is past the bound %g m/s", substep,
		          c->handle, lin, maxLin);
		return false;
	}
	double ang = mb->getBaseOmega().length();
	if (!(ang <= maxAng)) {
		set_error("bw_world_step: substep %d: character %d: root angular speed %g rad/s is past the bound %g rad/s",
		          substep, c->handle, ang, maxAng);
		return false;
	}
	for (int j = 0; j < c->bodyCount - 1; j++) {
		const btScalar *q = mb->getJointPosMultiDof(j);
		const btScalar *v = mb->getJointVelMultiDof(j);
		double s = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
		if (!finite(q[0] + q[1] + q[2] + q[3]) || !(s <= maxAng)) {
			set_error("bw_world_step: substep %d: character %d: joint %d angular speed %g rad/s is past the bound %g rad/s"
			          " (joint torque %g N m; largest contact force %g N on body %d)",
			          substep, c->handle, j, s, maxAng, c->torque[j].length(), c->maxContactForce, c->maxContactBody);
			return false;
		}
	}
	return true;
}

int world_step(World *w, int substeps) {
	w->contacts.clear();
	const double dt = w->params[BW_W_DT];
	// The kinematics arrays are valid at the top of every substep (set_state, restore, build and
	// the end of each substep keep them so).
	btVector3 P0[kMaxCharacters], H0[kMaxCharacters];
	const bool project = w->params[BW_W_MOMENTUM_PROJECTION] != 0;
	const bool articulatedContact = w->params[BW_W_CONTACT_MASS] != 0;
	for (int s = 0; s < substeps; s++) {
		for (int i = 0; i < w->charCount; i++) {
			Character *c = w->chars[i];
			if (c->rootFixed) {
				c->mb->setBaseVel(btVector3(0, 0, 0));
				c->mb->setBaseOmega(btVector3(0, 0, 0));
				character_kinematics(c);
			}
			for (int b = 0; b < c->bodyCount; b++) {
				c->bodyForce[b].setZero();
				c->bodyTorque[b].setZero();
			}
			c->inContact = false;
			c->maxContactForce = 0;
			c->maxContactBody = -1;
			c->sumTorque.setZero();
		}
		for (int i = 0; i < w->charCount; i++) character_add_forces(w->chars[i], s == 0, s);
		for (int i = 0; i < w->charCount; i++) {
			if (w->chars[i]->selfCollision) characters_collide(w->chars[i], w->chars[i], s);
			for (int j = i + 1; j < w->charCount; j++) characters_collide(w->chars[i], w->chars[j], s);
		}
		const long long period = kContactMassPeriod > dt ? std::llround(kContactMassPeriod / dt) : 1;
		for (int i = 0; i < w->charCount; i++) {
			Character *c = w->chars[i];
			// The momentum at the start of the substep, only where it will be projected (the
			// kinematics arrays still hold the start of the substep).
			if (project && !c->rootFixed && !c->inContact) character_momentum(c, P0[i], H0[i]);
			character_flush_forces(c);
			c->mb->computeAccelerationsArticulatedBodyAlgorithmMultiDof(dt, c->scratchR, c->scratchV, c->scratchM,
			                                                            false, false, false);
			character_finish_torques(c);
			c->mb->stepPositionsMultiDof(dt);
			character_kinematics(c);
			// (refreshed every kContactMassPeriod of simulated time, counted by the character, and
			// whenever unknown: a posture's masses change slowly)
			if (articulatedContact) {
				bool known = true;
				for (int b = 0; b < c->bodyCount; b++)
					if (c->defs[b].support && !std::isfinite(c->supportLambda[b][0])) known = false;
				c->supportInvMassAge += 1;
				if (!known || c->supportInvMassAge >= period) {
					character_support_inverse_mass(c);
					c->supportInvMassAge = 0;
				}
			}
			if (project && !c->rootFixed && !c->inContact) character_project_momentum(c, P0[i] + c->sumForce * dt, H0[i] + c->sumTorque * dt);
		}
		w->time += dt;
		w->substep += 1;
		for (int i = 0; i < w->charCount; i++) {
			if (!check_character(w, w->chars[i], s)) {
				w->diverged = true;
				return BW_DIVERGED;
			}
		}
	}
	for (int i = 0; i < w->charCount; i++) {
		Character *c = w->chars[i];
		for (int b = 0; b < c->bodyCount; b++) {
			c->extForce[b].setZero();
			c->extTorque[b].setZero();
			c->impForce[b].setZero();
			c->impTorque[b].setZero();
		}
	}
	return substeps;
}

// Snapshot layout, doubles: magic, version, character count, time, substep; then per character:
// body count, base position (3), world-to-base quaternion (4), velocities (6 + 3 * joints),
// joint quaternions (4 * joints), anchors (bodies * kMaxPoints * 4), loads (bodies * 12), the
// support bodies' articulated apparent inverse inertias (bodies * 36) and their age.
static const double kMagic = 1112757072.0;  // "BWSP"
static const double kVersion = 2;

static int character_snapshot_size(const Character *c) {
	int n = c->bodyCount, j = n - 1;
	return 1 + 3 + 4 + (6 + 3 * j) + 4 * j + n * kMaxPoints * 4 + n * 12 + 36 * n + 1;
}

int world_snapshot_size(const World *w) {
	int size = 5;
	for (int i = 0; i < w->charCount; i++) size += character_snapshot_size(w->chars[i]);
	return size;
}

static void put3(double *&o, const btVector3 &v) {
	*o++ = v.x(); *o++ = v.y(); *o++ = v.z();
}
static btVector3 get3(const double *&p) {
	btVector3 v(p[0], p[1], p[2]);
	p += 3;
	return v;
}

void world_snapshot(const World *w, double *o) {
	*o++ = kMagic;
	*o++ = kVersion;
	*o++ = w->charCount;
	*o++ = w->time;
	*o++ = w->substep;
	for (int i = 0; i < w->charCount; i++) {
		const Character *c = w->chars[i];
		const btMultiBody *mb = c->mb;
		const int joints = c->bodyCount - 1;
		*o++ = c->bodyCount;
		put3(o, mb->getBasePos());
		const btQuaternion &q = mb->getWorldToBaseRot();
		*o++ = q.x(); *o++ = q.y(); *o++ = q.z(); *o++ = q.w();
		const btScalar *v = mb->getVelocityVector();
		for (int k = 0; k < 6 + 3 * joints; k++) *o++ = v[k];
		for (int j = 0; j < joints; j++) {
			const btScalar *jq = mb->getJointPosMultiDof(j);
			for (int k = 0; k < 4; k++) *o++ = jq[k];
		}
		for (int b = 0; b < c->bodyCount; b++)
			for (int k = 0; k < kMaxPoints; k++) {
				const Anchor &a = c->anchors[b][k];
				*o++ = a.active; *o++ = a.x; *o++ = a.y; *o++ = a.z;
			}
		for (int b = 0; b < c->bodyCount; b++) {
			put3(o, c->extForce[b]);
			put3(o, c->extTorque[b]);
			put3(o, c->impForce[b]);
			put3(o, c->impTorque[b]);
		}
		for (int b = 0; b < c->bodyCount; b++)
			for (int k = 0; k < 36; k++) *o++ = c->supportLambda[b][k];
		*o++ = c->supportInvMassAge;
	}
}

bool world_restore(World *w, const double *p) {
	if (p[0] != kMagic || p[1] != kVersion) {
		set_error("bw_world_restore: not a snapshot of this module (magic %g, version %g)", p[0], p[1]);
		return false;
	}
	if (p[2] != w->charCount) {
		set_error("bw_world_restore: the snapshot holds %g characters, the world has %d", p[2], w->charCount);
		return false;
	}
	const double *scan = p + 5;
	for (int i = 0; i < w->charCount; i++) {
		if (scan[0] != w->chars[i]->bodyCount) {
			set_error("bw_world_restore: character %d: the snapshot has %g bodies, the character has %d", i, scan[0],
			          w->chars[i]->bodyCount);
			return false;
		}
		scan += character_snapshot_size(w->chars[i]);
	}
	w->time = p[3];
	w->substep = p[4];
	p += 5;
	for (int i = 0; i < w->charCount; i++) {
		Character *c = w->chars[i];
		btMultiBody *mb = c->mb;
		const int joints = c->bodyCount - 1;
		p++;
		mb->setBasePos(get3(p));
		mb->setWorldToBaseRot(btQuaternion(p[0], p[1], p[2], p[3]));
		p += 4;
		mb->setBaseOmega(btVector3(p[0], p[1], p[2]));
		mb->setBaseVel(btVector3(p[3], p[4], p[5]));
		p += 6;
		for (int j = 0; j < joints; j++) {
			mb->setJointVelMultiDof(j, p);
			p += 3;
		}
		for (int j = 0; j < joints; j++) {
			mb->setJointPosMultiDof(j, p);
			p += 4;
		}
		for (int b = 0; b < c->bodyCount; b++)
			for (int k = 0; k < kMaxPoints; k++) {
				Anchor &a = c->anchors[b][k];
				a.active = p[0]; a.x = p[1]; a.y = p[2]; a.z = p[3];
				p += 4;
			}
		for (int b = 0; b < c->bodyCount; b++) {
			c->extForce[b] = get3(p);
			c->extTorque[b] = get3(p);
			c->impForce[b] = get3(p);
			c->impTorque[b] = get3(p);
		}
		for (int b = 0; b < c->bodyCount; b++)
			for (int k = 0; k < 36; k++) c->supportLambda[b][k] = *p++;
		c->supportInvMassAge = *p++;
		character_kinematics(c);
	}
	w->diverged = false;
	w->contacts.clear();
	return true;
}

}  // namespace bw
