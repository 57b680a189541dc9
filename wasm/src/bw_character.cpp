// A character: a btMultiBody with a floating root and one spherical joint per non-root body.
//
// Frames. Our body frame has its origin at the joint pivot and, in the rest pose, is aligned with
// the world. Bullet's link frame sits at the link's COM with the same orientation, so a body
// frame's origin is the link COM minus R * com. Bullet's spherical joint position is the
// quaternion of the child frame relative to the parent frame (its cached parent-to-this rotation
// is the conjugate), which is exactly our joint rotation; its joint velocity is the child's
// angular velocity relative to the parent in the child frame, exactly our joint velocity. The base
// stores the world-to-base rotation (the conjugate of the root's orientation) and COM velocities.
#include "bw_world.h"

#include <cmath>
#include <new>

#include "BulletCollision/CollisionDispatch/btCollisionObject.h"
#include "BulletCollision/CollisionShapes/btBoxShape.h"
#include "BulletCollision/CollisionShapes/btCapsuleShape.h"
#include "BulletDynamics/Featherstone/btMultiBody.h"

namespace bw {

static btMatrix3x3 point_inertia(const btVector3 &r, double m) {
	// m (|r|^2 E - r r^T): the parallel-axis term.
	double rr = r.length2();
	return btMatrix3x3(m * (rr - r.x() * r.x()), -m * r.x() * r.y(), -m * r.x() * r.z(),
	                   -m * r.y() * r.x(), m * (rr - r.y() * r.y()), -m * r.y() * r.z(),
	                   -m * r.z() * r.x(), -m * r.z() * r.y(), m * (rr - r.z() * r.z()));
}

static btMatrix3x3 diag(const btVector3 &v) {
	return btMatrix3x3(v.x(), 0, 0, 0, v.y(), 0, 0, 0, v.z());
}

static void add_into(btMatrix3x3 &a, const btMatrix3x3 &b) {
	for (int i = 0; i < 3; i++) a[i] += b[i];
}

bool character_build(Character *c, World *w, const BodyDef *defs, int count) {
	c->world = w;
	c->bodyCount = count;
	for (int b = 0; b < count; b++) c->defs[b] = defs[b];
	const BodyDef &root = defs[0];
	c->mb = new btMultiBody(count - 1, root.mass, root.inertia, false, false);
	btMultiBody *mb = c->mb;
	for (int b = 1; b < count; b++) {
		const BodyDef &d = defs[b];
		const BodyDef &p = defs[d.parent];
		mb->setupSpherical(b - 1, d.mass, d.inertia, d.parent - 1, btQuaternion(0, 0, 0, 1),
		                   d.jointOffset - p.com, d.com, true);
	}
	mb->finalizeMultiDof();
	for (int b = 0; b < count; b++) c->supportLambda[b][0] = NAN;
	c->supportInvMassAge = 0;
	for (int j = 0; j < count - 1; j++) {
		for (int k = 0; k < 9; k++) c->implicitD[j][k] = 0;
		c->implicitScale[j] = 0;
		c->tauExplicit[j].setZero();
		c->jointVelBefore[j].setZero();
		mb->getLink(j).m_userPtr = c->implicitD[j];
	}
	mb->setLinearDamping(0);
	mb->setAngularDamping(0);
	mb->setUseGyroTerm(true);
	// Our own divergence bound (world params) replaces Bullet's silent velocity clamp.
	mb->setMaxCoordinateVelocity(1e30);
	mb->setMaxAppliedImpulse(1e30);
	mb->setCanSleep(false);
	mb->setBasePos(root.com);
	mb->setWorldToBaseRot(btQuaternion(0, 0, 0, 1));

	// PD inertias about each pivot, in the child frame; all frames are parallel in the rest pose.
	for (int b = 1; b < count; b++) {
		btMatrix3x3 body = diag(defs[b].inertia);
		add_into(body, point_inertia(defs[b].com, defs[b].mass));
		c->jointInertia[0][b - 1] = body;
		btMatrix3x3 sub(0, 0, 0, 0, 0, 0, 0, 0, 0);
		// Rest-pose offset of every body's pivot from b's pivot: walk the chain to b.
		for (int k = b; k < count; k++) {
			btVector3 off(0, 0, 0);
			int j = k;
			while (j != b && j > b) {
				off += defs[j].jointOffset;
				j = defs[j].parent;
			}
			if (j != b) continue;  // k is not in b's subtree
			add_into(sub, diag(defs[k].inertia));
			add_into(sub, point_inertia(off + defs[k].com, defs[k].mass));
		}
		c->jointInertia[1][b - 1] = sub;
	}

	for (int b = 0; b < count; b++) {
		const BodyDef &d = defs[b];
		c->target[b] = btQuaternion(0, 0, 0, 1);
		c->targetVel[b].setZero();
		c->gainScale[b] = 1;
		c->torque[b].setZero();
		c->extForce[b].setZero();
		c->extTorque[b].setZero();
		c->impForce[b].setZero();
		c->impTorque[b].setZero();
		c->shapeOffset[b] = d.shapeCenter - d.com;
		int n = 0;
		if (d.shape == 0) {
			btVector3 ax(0, 0, 0);
			ax[d.axis] = d.halfLength;
			c->points[b][n++] = {c->shapeOffset[b] + ax, d.radius};
			c->points[b][n++] = {c->shapeOffset[b] - ax, d.radius};
			btScalar height = 2 * d.halfLength;
			if (d.axis == 0) c->shapes[b] = new btCapsuleShapeX(d.radius, height);
			else if (d.axis == 1) c->shapes[b] = new btCapsuleShape(d.radius, height);
			else c->shapes[b] = new btCapsuleShapeZ(d.radius, height);
		} else {
			const btVector3 &h = d.halfExtents;
			for (int i = 0; i < 8; i++) {
				btVector3 corner((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
				c->points[b][n++] = {c->shapeOffset[b] + corner, 0.0};
			}
			btBoxShape *box = new btBoxShape(h);
			double m = h.x();
			if (h.y() < m) m = h.y();
			if (h.z() < m) m = h.z();
			box->setMargin(m * 0.1 < 0.005 ? m * 0.1 : 0.005);
			c->shapes[b] = box;
		}
		c->pointCount[b] = n;
		for (int i = 0; i < kMaxPoints; i++) c->anchors[b][i] = {0, 0, 0, 0};
		btCollisionObject *o = new btCollisionObject();
		o->setCollisionShape(c->shapes[b]);
		c->colliders[b] = o;
	}
	character_kinematics(c);
	// Rest-pose bounding boxes (the character was just built in its rest pose) decide the
	// self-collision pairs.
	for (int i = 0; i < count; i++)
		for (int j = 0; j < count; j++) {
			bool family = defs[j].parent == i || defs[i].parent == j;
			bool near = true;
			for (int k = 0; k < 3; k++)
				if (c->aabbMin[i][k] - 0.01 > c->aabbMax[j][k] || c->aabbMin[j][k] - 0.01 > c->aabbMax[i][k]) near = false;
			c->selfPairs[i][j] = i != j && !family && !near;
		}
	return true;
}

void character_free(Character *c) {
	for (int b = 0; b < c->bodyCount; b++) {
		delete c->colliders[b];
		delete c->shapes[b];
	}
	delete c->mb;
	c->mb = nullptr;
}

void character_set_state(Character *c, const double *pose, const double *vel) {
	btMultiBody *mb = c->mb;
	for (int b = 0; b < c->bodyCount; b++) c->supportLambda[b][0] = NAN;
	c->supportInvMassAge = 0;
	const BodyDef &root = c->defs[0];
	btQuaternion q(pose[3], pose[4], pose[5], pose[6]);
	q.normalize();
	btVector3 pivot(pose[0], pose[1], pose[2]);
	btVector3 comOff = quatRotate(q, root.com);
	mb->setBasePos(pivot + comOff);
	mb->setWorldToBaseRot(q.inverse());
	for (int j = 0; j < c->bodyCount - 1; j++) {
		const double *s = pose + 7 + 4 * j;
		btQuaternion jq(s[0], s[1], s[2], s[3]);
		jq.normalize();
		double v[4] = {jq.x(), jq.y(), jq.z(), jq.w()};
		mb->setJointPosMultiDof(j, v);
	}
	if (vel && !c->rootFixed) {
		btVector3 w(vel[3], vel[4], vel[5]);
		mb->setBaseVel(btVector3(vel[0], vel[1], vel[2]) + w.cross(comOff));
		mb->setBaseOmega(w);
	} else {
		mb->setBaseVel(btVector3(0, 0, 0));
		mb->setBaseOmega(btVector3(0, 0, 0));
	}
	for (int j = 0; j < c->bodyCount - 1; j++) {
		double v[3] = {0, 0, 0};
		if (vel) {
			v[0] = vel[6 + 3 * j];
			v[1] = vel[7 + 3 * j];
			v[2] = vel[8 + 3 * j];
		}
		mb->setJointVelMultiDof(j, v);
	}
	// A teleported character starts with fresh friction anchors.
	for (int b = 0; b < c->bodyCount; b++)
		for (int i = 0; i < kMaxPoints; i++) c->anchors[b][i].active = 0;
	character_kinematics(c);
}

void character_read_state(const Character *c, double *pose, double *vel) {
	const btMultiBody *mb = c->mb;
	const BodyDef &root = c->defs[0];
	btQuaternion q = mb->getWorldToBaseRot().inverse();
	btVector3 comOff = quatRotate(q, root.com);
	btVector3 pivot = mb->getBasePos() - comOff;
	if (pose) {
		pose[0] = pivot.x(); pose[1] = pivot.y(); pose[2] = pivot.z();
		pose[3] = q.x(); pose[4] = q.y(); pose[5] = q.z(); pose[6] = q.w();
		for (int j = 0; j < c->bodyCount - 1; j++) {
			const btScalar *s = mb->getJointPosMultiDof(j);
			for (int k = 0; k < 4; k++) pose[7 + 4 * j + k] = s[k];
		}
	}
	if (vel) {
		btVector3 w = mb->getBaseOmega();
		btVector3 v = mb->getBaseVel() - w.cross(comOff);
		vel[0] = v.x(); vel[1] = v.y(); vel[2] = v.z();
		vel[3] = w.x(); vel[4] = w.y(); vel[5] = w.z();
		for (int j = 0; j < c->bodyCount - 1; j++) {
			const btScalar *s = mb->getJointVelMultiDof(j);
			for (int k = 0; k < 3; k++) vel[6 + 3 * j + k] = s[k];
		}
	}
}

void character_kinematics(Character *c) {
	const btMultiBody *mb = c->mb;
	c->rot[0] = mb->getWorldToBaseRot().inverse();
	c->R[0].setRotation(c->rot[0]);
	c->pos[0] = mb->getBasePos();
	c->vel[0] = mb->getBaseVel();
	c->omega[0] = mb->getBaseOmega();
	for (int b = 1; b < c->bodyCount; b++) {
		const BodyDef &d = c->defs[b];
		int p = d.parent;
		const btScalar *jq = mb->getJointPosMultiDof(b - 1);
		const btScalar *jv = mb->getJointVelMultiDof(b - 1);
		c->rot[b] = c->rot[p] * btQuaternion(jq[0], jq[1], jq[2], jq[3]);
		c->R[b].setRotation(c->rot[b]);
		btVector3 pivotRel = c->R[p] * (d.jointOffset - c->defs[p].com);
		btVector3 pivot = c->pos[p] + pivotRel;
		btVector3 comRel = c->R[b] * d.com;
		c->pos[b] = pivot + comRel;
		c->omega[b] = c->omega[p] + c->R[b] * btVector3(jv[0], jv[1], jv[2]);
		c->vel[b] = c->vel[p] + c->omega[p].cross(pivotRel) + c->omega[b].cross(comRel);
	}
	// Bounding boxes of the shapes, for the ground test and the character-character test.
	for (int b = 0; b < c->bodyCount; b++) {
		const BodyDef &d = c->defs[b];
		const btMatrix3x3 &R = c->R[b];
		btVector3 center = c->pos[b] + R * c->shapeOffset[b];
		btVector3 ext;
		if (d.shape == 0) {
			btVector3 a = R.getColumn(d.axis) * d.halfLength;
			ext = btVector3(std::fabs(a.x()), std::fabs(a.y()), std::fabs(a.z())) +
			      btVector3(d.radius, d.radius, d.radius);
		} else {
			const btVector3 &h = d.halfExtents;
			for (int i = 0; i < 3; i++)
				ext[i] = std::fabs(R[i][0]) * h.x() + std::fabs(R[i][1]) * h.y() + std::fabs(R[i][2]) * h.z();
		}
		c->aabbMin[b] = center - ext;
		c->aabbMax[b] = center + ext;
		if (b == 0) {
			c->allMin = c->aabbMin[0];
			c->allMax = c->aabbMax[0];
		} else {
			c->allMin.setMin(c->aabbMin[b]);
			c->allMax.setMax(c->aabbMax[b]);
		}
	}
}

void character_read_bodies(Character *c, double *out) {
	for (int b = 0; b < c->bodyCount; b++) {
		btVector3 origin = c->pos[b] - c->R[b] * c->defs[b].com;
		const btQuaternion &q = c->rot[b];
		double *o = out + 7 * b;
		o[0] = origin.x(); o[1] = origin.y(); o[2] = origin.z();
		o[3] = q.x(); o[4] = q.y(); o[5] = q.z(); o[6] = q.w();
	}
}

void character_add_wrench(Character *c, int b, const btVector3 &f, const btVector3 &t) {
	c->bodyForce[b] += f;
	c->bodyTorque[b] += t;
}

void character_flush_forces(Character *c) {
	btMultiBody *mb = c->mb;
	mb->clearForcesAndTorques();
	btVector3 F(0, 0, 0), T(0, 0, 0);
	for (int b = 0; b < c->bodyCount; b++) {
		const btVector3 &f = c->bodyForce[b], &t = c->bodyTorque[b];
		F += f;
		T += c->pos[b].cross(f) + t;
		if (b == 0) {
			mb->addBaseForce(f);
			mb->addBaseTorque(t);
		} else {
			btMultibodyLink &link = mb->getLink(b - 1);
			link.m_appliedForce = f;
			link.m_appliedTorque = t;
		}
	}
	c->sumForce = F;
	c->sumTorque = T;
	if (!c->passive)
		for (int j = 0; j < c->bodyCount - 1; j++) {
			btScalar *q = mb->getJointTorqueMultiDof(j);
			q[0] = c->tauExplicit[j].x();
			q[1] = c->tauExplicit[j].y();
			q[2] = c->tauExplicit[j].z();
		}
}

void character_finish_torques(Character *c) {
	if (c->passive) return;
	const double inv = 1.0 / c->world->params[3];
	const btMatrix3x3 *I = c->jointInertia[c->inertiaMode];
	for (int j = 0; j < c->bodyCount - 1; j++) {
		const btScalar *jv = c->mb->getJointVelMultiDof(j);
		btVector3 qdd = (btVector3(jv[0], jv[1], jv[2]) - c->jointVelBefore[j]) * inv;
		c->torque[j] = c->tauExplicit[j] - (I[j] * qdd) * c->implicitScale[j];
	}
}

void character_apply_point_load(Character *c, int body, const btVector3 &point, const btVector3 &f, bool impulse) {
	btVector3 t = (point - c->pos[body]).cross(f);
	if (impulse) {
		double inv = 1.0 / c->world->params[3];
		c->impForce[body] += f * inv;
		c->impTorque[body] += t * inv;
	} else {
		c->extForce[body] += f;
		c->extTorque[body] += t;
	}
}

void character_add_forces(Character *c, bool firstSubstep, int substepIndex) {
	World *w = c->world;
	btVector3 g(w->params[0], w->params[1], w->params[2]);
	for (int b = 0; b < c->bodyCount; b++) {
		btVector3 f = g * c->defs[b].mass + c->extForce[b];
		btVector3 t = c->extTorque[b];
		if (firstSubstep) {
			f += c->impForce[b];
			t += c->impTorque[b];
		}
		character_add_wrench(c, b, f, t);
	}
	btMultiBody *mb = c->mb;
	const int joints = c->bodyCount - 1;
	const double dt = w->params[3];
	if (c->passive) {
		for (int j = 0; j < joints; j++) {
			c->torque[j].setZero();
			c->tauExplicit[j].setZero();
			c->implicitScale[j] = 0;
			for (int k = 0; k < 9; k++) c->implicitD[j][k] = 0;
		}
	} else {
		const btMatrix3x3 *I = c->jointInertia[c->inertiaMode];
		for (int j = 0; j < joints; j++) {
			const btScalar *jq = mb->getJointPosMultiDof(j);
			const btScalar *jv = mb->getJointVelMultiDof(j);
			btQuaternion q(jq[0], jq[1], jq[2], jq[3]);
			// Error rotation from the current child frame to the target child frame, in the child frame.
			btQuaternion e = q.inverse() * c->target[j];
			if (e.w() < 0) e = -e;
			btVector3 v(e.x(), e.y(), e.z());
			double s = v.length();
			btVector3 axisAngle = s > 1e-12 ? v * (2.0 * std::atan2(s, e.w()) / s) : v * 2.0;
			double kp = c->kp * c->gainScale[j], kv = c->kv * c->gainScale[j];
			btVector3 omega(jv[0], jv[1], jv[2]);
			// Stable PD: the stiffness acts on the position one step ahead (e + dt * (omega_t - omega),
			// the target moving on at its velocity omega_t), and the velocity terms are implicit
			// through the hook: (M + dt B + dt^2 K) qdd = tau.
			btVector3 tau = I[j] * (axisAngle * kp + (c->targetVel[j] - omega) * (kv + dt * kp));
			double mag = tau.length();
			if (mag > c->maxTorque) tau *= c->maxTorque / mag;
			double scale = dt * kv + dt * dt * kp;
			if (mag > c->maxTorque) scale *= c->maxTorque / mag;
			c->implicitScale[j] = scale;
			for (int r = 0; r < 3; r++)
				for (int k = 0; k < 3; k++) c->implicitD[j][3 * r + k] = scale * I[j][r][k];
			c->tauExplicit[j] = tau;
			c->jointVelBefore[j] = omega;
		}
	}
	character_root_servo(c);
	character_ground_contacts(c, substepIndex);
}


// After a substep's articulated-body pass (its factors still cached in the multibody, the servo's
// implicit terms in them) and the step of the positions: for each support body, the whole
// character's apparent inverse inertia at that body's centre of mass, J M^-1 J^T over its three
// linear and three angular velocities, with M the joint-space inertia the pass solved against
// (M + dt B + dt^2 K: a stiff ankle carries the leg and the body above it, and holds the foot's
// rocking). Six Jacobians and six solves per foot.
void character_support_inverse_mass(Character *c) {
	btMultiBody *mb = c->mb;
	const int n = 6 + mb->getNumDofs();
	c->jac.resize(6 * n);
	c->jacAcc.resize(6 * n);
	const btVector3 zero(0, 0, 0);
	for (int b = 0; b < c->bodyCount; b++) {
		if (!c->defs[b].support) continue;
		for (int a = 0; a < 6; a++) {
			btVector3 axis(a % 3 == 0, a % 3 == 1, a % 3 == 2);
			btScalar *j = &c->jac[a * n];
			if (a < 3) mb->fillConstraintJacobianMultiDof(b - 1, c->pos[b], zero, axis, j, c->scratchR, c->scratchV, c->scratchM);
			else mb->fillConstraintJacobianMultiDof(b - 1, c->pos[b], axis, zero, j, c->scratchR, c->scratchV, c->scratchM);
			mb->calcAccelerationDeltasMultiDof(j, &c->jacAcc[a * n], c->scratchR, c->scratchV);
		}
		bool finite = true;
		for (int r = 0; r < 6; r++)
			for (int k = r; k < 6; k++) {
				double s = 0;
				for (int i = 0; i < n; i++) s += c->jac[r * n + i] * c->jacAcc[k * n + i];
				c->supportLambda[b][6 * r + k] = c->supportLambda[b][6 * k + r] = s;
				if (!std::isfinite(s)) finite = false;
			}
		if (!finite) c->supportLambda[b][0] = NAN;
	}
}

// The inverse effective mass of a support body's character for a force along unit n at r (from
// the body's centre of mass, world), from its apparent inverse inertia: u^T L u, u = (n, r x n).
double character_support_inverse_mass_at(const Character *c, int b, const btVector3 &r, const btVector3 &n) {
	const double *L = c->supportLambda[b];
	btVector3 m = r.cross(n);
	const double u[6] = {n.x(), n.y(), n.z(), m.x(), m.y(), m.z()};
	double s = 0;
	for (int i = 0; i < 6; i++)
		for (int k = 0; k < 6; k++) s += u[i] * L[6 * i + k] * u[k];
	return s;
}

}  // namespace bw
