// The root servo: drives a character's root toward a moving target (for a character that follows
// motion capture, e.g. the paper's attacker), evaluated every substep.
//
// It is applied as a rigid-body acceleration field, not as a force on the root body alone: every
// body b gets F_b = m_b (a + alpha x (x_b - x_root)) at its COM and T_b = I_b alpha, with
//   a     = omega^2 (p_target - p_root) + 2 zeta omega (v_target - v_root)
//   alpha = omega^2 axisAngle(q_target q_root^-1) + 2 zeta omega (w_target - w_root)
// (root pivot position p, world rotation q, velocities v and w, all world frame). A servo force of
// the whole body's size on the light pelvis alone would whip the limbs; the field moves the body
// as one and leaves the joints to the joint servo. The target moves on at its velocity between
// calls (p_target + v_target * (t - t_set)).
#include <cmath>

#include "BulletDynamics/Featherstone/btMultiBody.h"
#include "bw_world.h"

namespace bw {

void character_set_root_target(Character *c, const double *in, double omega, double zeta) {
	RootServo &s = c->rootServo;
	s.active = omega > 0;
	s.pos = btVector3(in[0], in[1], in[2]);
	s.rot = btQuaternion(in[3], in[4], in[5], in[6]);
	s.rot.normalize();
	s.vel = btVector3(in[7], in[8], in[9]);
	s.omega = btVector3(in[10], in[11], in[12]);
	s.kp = omega * omega;
	s.kv = 2 * zeta * omega;
	s.timeSet = c->world->time;
}

void character_root_servo(Character *c) {
	const RootServo &s = c->rootServo;
	if (!s.active || c->rootFixed) return;
	const double t = c->world->time - s.timeSet;
	const btMatrix3x3 &R0 = c->R[0];
	const btVector3 pivot = c->pos[0] - R0 * c->defs[0].com;
	const btVector3 &w0 = c->omega[0];
	const btVector3 vPivot = c->vel[0] + w0.cross(pivot - c->pos[0]);
	// The target rotation moves on at its angular velocity too (first order is enough here).
	btVector3 spin = s.omega * t;
	double angle = spin.length();
	btQuaternion qt = angle > 1e-12 ? btQuaternion(spin / angle, angle) * s.rot : s.rot;
	btQuaternion e = qt * c->rot[0].inverse();
	if (e.w() < 0) e = -e;
	btVector3 v(e.x(), e.y(), e.z());
	double n = v.length();
	btVector3 axisAngle = n > 1e-12 ? v * (2.0 * std::atan2(n, e.w()) / n) : v * 2.0;
	btVector3 a = (s.pos + s.vel * t - pivot) * s.kp + (s.vel - vPivot) * s.kv;
	btVector3 alpha = axisAngle * s.kp + (s.omega - w0) * s.kv;
	for (int b = 0; b < c->bodyCount; b++) {
		const BodyDef &d = c->defs[b];
		btVector3 f = (a + alpha.cross(c->pos[b] - pivot)) * d.mass;
		const btMatrix3x3 &R = c->R[b];
		btVector3 tq = R * ((alpha * R) * d.inertia);  // R I R^T alpha
		character_add_wrench(c, b, f, tq);
	}
}

}  // namespace bw
