// Exact discrete momentum balance.
//
// Semi-implicit Euler in joint coordinates (velocities from the accelerations at q_n, positions
// with the new velocities) does not conserve the momentum of an articulated body: the map from
// joint velocities to momentum depends on q, and it drifts at first order in dt (about 1e-3 per
// second for a tumbling humanoid at dt = 0.0005). After each substep we therefore add one rigid
// twist to the whole character (every body, joints unchanged) so that its linear momentum and its
// angular momentum about the world origin equal their values at the start of the substep plus the
// external impulses of the substep (gravity, contacts, loads; the servo's torques are internal).
// The correction is O(dt^2) per substep, so the integrator keeps its order. It is made only in
// flight: a substep in which a contact force acted on the character is left to the integrator
// (a whole-body twist is the wrong correction for a body held by stiff contacts: it pumped energy
// into a ragdoll at rest), as is a character with a fixed root.
#include "bw_world.h"

#include "BulletDynamics/Featherstone/btMultiBody.h"

namespace bw {

void character_momentum(const Character *c, btVector3 &linear, btVector3 &angular) {
	linear.setZero();
	angular.setZero();
	for (int b = 0; b < c->bodyCount; b++) {
		const double m = c->defs[b].mass;
		btVector3 p = c->vel[b] * m;
		linear += p;
		const btMatrix3x3 &R = c->R[b];
		btVector3 local = (c->omega[b] * R) * c->defs[b].inertia;  // R^T w, scaled
		angular += c->pos[b].cross(p) + R * local;
	}
}

void character_project_momentum(Character *c, const btVector3 &linear, const btVector3 &angular) {
	btVector3 P, H;
	character_momentum(c, P, H);
	double M = 0;
	btVector3 com(0, 0, 0);
	for (int b = 0; b < c->bodyCount; b++) {
		M += c->defs[b].mass;
		com += c->pos[b] * c->defs[b].mass;
	}
	com /= M;
	// Composite inertia about the system COM.
	btMatrix3x3 I(0, 0, 0, 0, 0, 0, 0, 0, 0);
	for (int b = 0; b < c->bodyCount; b++) {
		const BodyDef &d = c->defs[b];
		const btMatrix3x3 &R = c->R[b];
		btMatrix3x3 RI = R.scaled(d.inertia);
		btMatrix3x3 body = RI.timesTranspose(R);
		btVector3 r = c->pos[b] - com;
		double rr = r.length2();
		for (int i = 0; i < 3; i++)
			for (int k = 0; k < 3; k++) body[i][k] += d.mass * ((i == k ? rr : 0) - r[i] * r[k]);
		for (int i = 0; i < 3; i++) I[i] += body[i];
	}
	btVector3 dP = linear - P;
	btVector3 dH = angular - H;
	// A twist (w, v at the COM) changes P by M v and H about the origin by I w + com x M v.
	btVector3 v = dP / M;
	btVector3 w = I.inverse() * (dH - com.cross(dP));
	btMultiBody *mb = c->mb;
	mb->setBaseOmega(mb->getBaseOmega() + w);
	mb->setBaseVel(mb->getBaseVel() + v + w.cross(c->pos[0] - com));
	for (int b = 0; b < c->bodyCount; b++) {
		c->omega[b] += w;
		c->vel[b] += v + w.cross(c->pos[b] - com);
	}
}

}  // namespace bw
