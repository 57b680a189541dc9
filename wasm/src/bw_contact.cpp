// Contact forces. All contacts are penalty forces computed from the state at the start of the
// substep, so the multibody can be advanced directly (no constraint solver):
//
// - Ground: analytic against the plane y = groundY. Each body carries fixed points (a capsule's two
//   end-sphere centres, a box's eight corners). A point below the plane gets a spring-damper normal
//   force (never pulling) and a tangential spring to an anchor with a Coulomb cap: while the cap
//   holds the point sticks, past it the anchor slides (no creep under load). Support bodies (the
//   feet) use the foot stiffness and add the paper's friction against spinning about the normal.
// - Character against character: a bounding-box test of the two characters, then of body pairs,
//   then Bullet's narrowphase (capsule and box algorithms) for the pairs that overlap; each point
//   gets a spring-damper normal force and a Coulomb-capped viscous friction force.
#include <algorithm>
#include <cmath>

#include "BulletCollision/BroadphaseCollision/btDispatcher.h"
#include "BulletCollision/CollisionDispatch/btCollisionDispatcher.h"
#include "BulletCollision/CollisionDispatch/btCollisionObject.h"
#include "BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h"
#include "BulletCollision/CollisionDispatch/btManifoldResult.h"
#include "BulletCollision/BroadphaseCollision/btCollisionAlgorithm.h"
#include "BulletDynamics/Featherstone/btMultiBody.h"
#include "bw_world.h"
#include "burst_physics.h"

namespace bw {

static void record(World *w, int substep, int kind, int charA, int bodyA, int charB, int bodyB,
                   const btVector3 &p, const btVector3 &n, double normalImpulse, const btVector3 &imp) {
	if (w->params[BW_W_RECORD_CONTACTS] == 0) return;
	double r[BW_CONTACT_STRIDE] = {double(substep), double(kind), double(charA), double(bodyA),
	                               double(charB), double(bodyB), p.x(), p.y(), p.z(), n.x(), n.y(), n.z(),
	                               normalImpulse, imp.x(), imp.y(), imp.z()};
	w->contacts.insert(w->contacts.end(), r, r + BW_CONTACT_STRIDE);
}

static void add_force_at(Character *c, int b, const btVector3 &point, const btVector3 &f) {
	c->inContact = true;
	double m = f.length();
	if (m > c->maxContactForce) {
		c->maxContactForce = m;
		c->maxContactBody = b;
	}
	character_add_wrench(c, b, f, (point - c->pos[b]).cross(f));
}

// 1 / m_eff of body b for a force along unit n at r (from the COM, world): 1/m + (r x n) I^-1 (r x n).
static double inv_effective_mass(const Character *c, int b, const btVector3 &r, const btVector3 &n) {
	const BodyDef &d = c->defs[b];
	btVector3 u = r.cross(n) * c->R[b];  // in the body frame
	return 1.0 / d.mass + u.x() * u.x() / d.inertia.x() + u.y() * u.y() / d.inertia.y() + u.z() * u.z() / d.inertia.z();
}

void character_ground_contacts(Character *c, int substepIndex) {
	World *w = c->world;
	const double *P = w->params;
	const double groundY = P[BW_W_GROUND_Y];
	const double mu = P[BW_W_FRICTION];
	const double dt = P[BW_W_DT];
	const bool enabled = P[BW_W_GROUND_ENABLED] != 0;
	const double tr = P[BW_W_TANGENT_RATIO];
	const bool articulated = P[BW_W_CONTACT_MASS] != 0;
	for (int b = 0; b < c->bodyCount; b++) {
		Anchor *anchors = c->anchors[b];
		if (!enabled || c->aabbMin[b].y() >= groundY) {
			for (int i = 0; i < c->pointCount[b]; i++) anchors[i].active = 0;
			continue;
		}
		const bool support = c->defs[b].support;
		const double k = support ? P[BW_W_FOOT_STIFFNESS] : P[BW_W_BODY_STIFFNESS];
		const double damp = support ? P[BW_W_FOOT_DAMPING] : P[BW_W_BODY_DAMPING];
		const btMatrix3x3 &R = c->R[b];
		btVector3 world[kMaxPoints];
		int active = 0;
		for (int i = 0; i < c->pointCount[b]; i++) {
			const GroundPoint &gp = c->points[b][i];
			world[i] = c->pos[b] + R * gp.local;
			if (groundY + gp.radius - world[i].y() > 0) active++;
			else anchors[i].active = 0;
		}
		btVector3 total(0, 0, 0), centre(0, 0, 0);
		double normalTotal = 0;
		for (int i = 0; active > 0 && i < c->pointCount[b]; i++) {
			double depth = groundY + c->points[b][i].radius - world[i].y();
			if (depth <= 0) continue;
			// Forces act at the point's material centre (a sphere's centre, a box's corner), and the
			// friction spring stretches with it: a capsule rolls freely, and the spring's work
			// matches its force (a spring on the moving lowest point of a rolling sphere is not
			// conservative and fed energy into a ragdoll at rest). The vertical normal force has
			// the same line of action through the centre as through the surface point.
			btVector3 cp(world[i].x(), groundY, world[i].z());
			btVector3 r = world[i] - c->pos[b];
			btVector3 v = c->vel[b] + c->omega[b].cross(r);
			// Each point against its share s of the body's inverse effective mass (single body,
			// along the normal): the stiffness is capped where dt^2 k s would reach 1, so that
			// omega dt stays below 1 for any setting, and the velocity terms are implicit. A
			// static load still sees the (capped) stiffness: the feet stay stiff under the body.
			// A support body may count the character's mass behind it, through its joints
			// (BW_W_CONTACT_MASS): a foot under a stiff ankle carries the body, and against the
			// foot's own mass alone the cap and the implicit damping soften it so much at steps of
			// 1 ms and more that a standing character sinks, rocks and topples within 2 s.
			const bool whole = support && articulated && std::isfinite(c->supportLambda[b][0]);
			double sh = active * (whole ? character_support_inverse_mass_at(c, b, r, btVector3(0, 1, 0)) : inv_effective_mass(c, b, r, btVector3(0, 1, 0)));
			double ke = k / (1 + k * dt * dt * sh);
			double cv = damp + ke * dt;
			double fn = ke * depth - cv * v.y() / (1 + cv * dt * sh);
			if (fn < 0) fn = 0;
			Anchor &a = anchors[i];
			if (a.active == 0) {
				a.active = 1;
				a.x = cp.x();
				a.y = groundY;
				a.z = cp.z();
			}
			// (Integrated against the whole character, the friction spring has a cap of its own, from
			// the horizontal mass at the point: a foot moves sideways more freely than it sinks.)
			const double sht = whole ? active * std::max(character_support_inverse_mass_at(c, b, r, btVector3(1, 0, 0)), character_support_inverse_mass_at(c, b, r, btVector3(0, 0, 1))) : sh;
			const double kt = whole ? ke * tr / (1 + ke * tr * dt * dt * sht) : ke * tr, cvt = cv * tr, dv = 1 + cvt * dt * sht;
			double fx = -kt * (cp.x() - a.x) - cvt * v.x() / dv;
			double fz = -kt * (cp.z() - a.z) - cvt * v.z() / dv;
			double ft = std::sqrt(fx * fx + fz * fz);
			double cap = mu * fn;
			if (ft > cap) {
				double s = ft > 0 ? cap / ft : 0;
				fx *= s;
				fz *= s;
				// Slide the anchor so that the spring gives the capped force.
				a.x = cp.x() + (fx + cvt * v.x() / dv) / kt;
				a.z = cp.z() + (fz + cvt * v.z() / dv) / kt;
			}
			btVector3 f(fx, fn, fz);
			add_force_at(c, b, world[i], f);
			total += f;
			centre += cp * fn;
			normalTotal += fn;
		}
		if (normalTotal <= 0) continue;
		if (support) {
			double spin = c->omega[b].y();
			const double cs = P[BW_W_FOOT_SPIN_DAMPING];
			btVector3 u = btVector3(0, 1, 0) * R;  // the normal in the body frame
			const btVector3 &I = c->defs[b].inertia;
			double In = u.x() * u.x() * I.x() + u.y() * u.y() * I.y() + u.z() * u.z() * I.z();
			double tau = -cs * spin / (1 + cs * dt / In);
			double cap = mu * normalTotal * P[BW_W_FOOT_SPIN_RADIUS];
			if (tau > cap) tau = cap;
			if (tau < -cap) tau = -cap;
			character_add_wrench(c, b, btVector3(0, 0, 0), btVector3(0, tau, 0));
		}
		record(w, substepIndex, 0, c->handle, b, 0, -1, centre / normalTotal, btVector3(0, 1, 0),
		       normalTotal * dt, total * dt);
	}
}

namespace {

struct PointCollector : public btManifoldResult {
	static constexpr int kMax = 16;
	int count = 0;
	btVector3 normal[kMax], point[kMax];
	double depth[kMax];
	PointCollector(const btCollisionObjectWrapper *a, const btCollisionObjectWrapper *b) : btManifoldResult(a, b) {}
	void addContactPoint(const btVector3 &normalOnBInWorld, const btVector3 &pointInWorld, btScalar d) override {
		if (d >= 0 || count >= kMax) return;
		normal[count] = normalOnBInWorld;
		point[count] = pointInWorld;
		depth[count] = d;
		count++;
	}
};

bool overlap(const btVector3 &amin, const btVector3 &amax, const btVector3 &bmin, const btVector3 &bmax) {
	return amin.x() <= bmax.x() && bmin.x() <= amax.x() && amin.y() <= bmax.y() && bmin.y() <= amax.y() &&
	       amin.z() <= bmax.z() && bmin.z() <= amax.z();
}

void place_collider(Character *c, int b) {
	btTransform t(c->R[b], c->pos[b] + c->R[b] * c->shapeOffset[b]);
	c->colliders[b]->setWorldTransform(t);
}

}  // namespace

void characters_collide(Character *a, Character *b, int substepIndex) {
	const bool self = a == b;
	if (!self && !overlap(a->allMin, a->allMax, b->allMin, b->allMax)) return;
	World *w = a->world;
	const double *P = w->params;
	const double k = P[BW_W_CHAR_STIFFNESS], damp = P[BW_W_CHAR_DAMPING], mu = P[BW_W_CHAR_FRICTION];
	const double dt = P[BW_W_DT];
	btDispatcherInfo info;
	for (int i = 0; i < a->bodyCount; i++) {
		if (!self && !overlap(a->aabbMin[i], a->aabbMax[i], b->allMin, b->allMax)) continue;
		for (int j = self ? i + 1 : 0; j < b->bodyCount; j++) {
			if (self && !a->selfPairs[i][j]) continue;
			if (!overlap(a->aabbMin[i], a->aabbMax[i], b->aabbMin[j], b->aabbMax[j])) continue;
			place_collider(a, i);
			place_collider(b, j);
			btCollisionObjectWrapper wa(nullptr, a->shapes[i], a->colliders[i], a->colliders[i]->getWorldTransform(), -1, i);
			btCollisionObjectWrapper wb(nullptr, b->shapes[j], b->colliders[j], b->colliders[j]->getWorldTransform(), -1, j);
			btCollisionAlgorithm *algo = w->dispatcher->findAlgorithm(&wa, &wb, nullptr, BT_CONTACT_POINT_ALGORITHMS);
			if (!algo) continue;
			PointCollector res(&wa, &wb);
			algo->processCollision(&wa, &wb, info, &res);
			algo->~btCollisionAlgorithm();
			w->dispatcher->freeCollisionAlgorithm(algo);
			for (int n = 0; n < res.count; n++) {
				const btVector3 &nrm = res.normal[n];  // from B into A
				btVector3 p = res.point[n] + nrm * (0.5 * res.depth[n]);
				btVector3 va = a->vel[i] + a->omega[i].cross(p - a->pos[i]);
				btVector3 vb = b->vel[j] + b->omega[j].cross(p - b->pos[j]);
				btVector3 vr = va - vb;
				double vn = vr.dot(nrm);
				double invm = inv_effective_mass(a, i, p - a->pos[i], nrm) + inv_effective_mass(b, j, p - b->pos[j], nrm);
				// As on the ground: stiffness capped by the pair's effective mass, velocity terms implicit.
				double sh = res.count * invm;
				double ke = k / (1 + k * dt * dt * sh);
				double cv = damp + ke * dt;
				double denom = 1 + cv * dt * sh;
				double fn = ke * (-res.depth[n]) - cv * vn / denom;
				if (fn <= 0) continue;
				btVector3 vt = vr - nrm * vn;
				double speed = vt.length();
				btVector3 f = nrm * fn;
				if (speed > 1e-12) {
					double ft = damp * speed / denom;
					if (ft > mu * fn) ft = mu * fn;
					f -= vt * (ft / speed);
				}
				add_force_at(a, i, p, f);
				add_force_at(b, j, p, -f);
				record(w, substepIndex, self ? 2 : 1, a->handle, i, b->handle, j, p, nrm, fn * dt, f * dt);
			}
		}
	}
}

}  // namespace bw
