// The flat C API (burst_physics.h): generational handles, input checks, and the calls into bw_*.
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <malloc.h>  // mallinfo, for bw_heap_used
#include <new>

#include "BulletDynamics/Featherstone/btMultiBody.h"
#include "burst_physics.h"
#include "bw_world.h"

#ifdef __EMSCRIPTEN__
#include <emscripten/emscripten.h>
#define BW_EXPORT extern "C" EMSCRIPTEN_KEEPALIVE
#else
#define BW_EXPORT extern "C"
#endif

namespace bw {

static char g_error[512] = "";

void set_error(const char *fmt, ...) {
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(g_error, sizeof g_error, fmt, ap);
	va_end(ap);
}

// A handle is (generation << 12) | (slot + 1): a stale handle's generation no longer matches.
template <typename T, int N>
struct Table {
	T *ptr[N] = {};
	unsigned gen[N] = {};
	int add(T *p) {
		for (int i = 0; i < N; i++)
			if (!ptr[i]) {
				ptr[i] = p;
				gen[i] = (gen[i] + 1) & 0x7ffff;
				if (gen[i] == 0) gen[i] = 1;
				return int((gen[i] << 12) | unsigned(i + 1));
			}
		return 0;
	}
	T *get(int h) const {
		if (h <= 0) return nullptr;
		int i = (h & 0xfff) - 1;
		if (i < 0 || i >= N || !ptr[i] || gen[i] != (unsigned(h) >> 12)) return nullptr;
		return ptr[i];
	}
	void remove(int h) { ptr[(h & 0xfff) - 1] = nullptr; }
};

static Table<World, 64> g_worlds;
static Table<Character, 256> g_chars;

static World *world_of(int h, const char *fn) {
	World *w = g_worlds.get(h);
	if (!w) set_error("%s: world handle %d is not a live world (destroyed, or never created)", fn, h);
	return w;
}

static Character *char_of(int h, const char *fn) {
	Character *c = g_chars.get(h);
	if (!c) set_error("%s: character handle %d is not a live character (destroyed, or never created)", fn, h);
	return c;
}

static bool check_finite(const double *v, int n, const char *fn, const char *field) {
	for (int i = 0; i < n; i++)
		if (!std::isfinite(v[i])) {
			set_error("%s: %s[%d]: expected a finite number, got %g", fn, field, i, v[i]);
			return false;
		}
	return true;
}

static bool check_quats(const double *q, int count, int stride0, const char *fn, const char *field) {
	for (int j = 0; j < count; j++) {
		const double *s = q + stride0 + 4 * j;
		double n = s[0] * s[0] + s[1] * s[1] + s[2] * s[2] + s[3] * s[3];
		if (!(n > 1e-12)) {
			set_error("%s: %s: quaternion %d has length %g, expected a unit quaternion", fn, field, j, std::sqrt(n));
			return false;
		}
	}
	return true;
}

static bool read_body(const double *s, int b, int count, BodyDef &d) {
	const char *fn = "bw_character_create";
	for (int k = 0; k < BW_BODY_STRIDE; k++)
		if (!std::isfinite(s[k])) {
			set_error("%s: bodies[%d] field %d: expected a finite number, got %g", fn, b, k, s[k]);
			return false;
		}
	int parent = int(s[BW_BODY_PARENT]);
	if (double(parent) != s[BW_BODY_PARENT] || (b == 0 ? parent != -1 : (parent < 0 || parent >= b))) {
		set_error("%s: bodies[%d].parent: expected %s, got %g", fn, b, b == 0 ? "-1 (the root)" : "an earlier body index",
		          s[BW_BODY_PARENT]);
		return false;
	}
	d.parent = parent;
	d.jointOffset = btVector3(s[1], s[2], s[3]);
	d.mass = s[BW_BODY_MASS];
	if (!(d.mass > 0)) {
		set_error("%s: bodies[%d].mass: expected > 0 kg, got %g", fn, b, d.mass);
		return false;
	}
	d.com = btVector3(s[5], s[6], s[7]);
	d.inertia = btVector3(s[8], s[9], s[10]);
	for (int k = 0; k < 3; k++)
		if (!(d.inertia[k] > 0)) {
			set_error("%s: bodies[%d].inertia[%d]: expected > 0 kg m^2, got %g", fn, b, k, d.inertia[k]);
			return false;
		}
	d.shape = int(s[BW_BODY_SHAPE]);
	d.shapeCenter = btVector3(s[12], s[13], s[14]);
	if (s[BW_BODY_SHAPE] == 0) {
		d.axis = int(s[15]);
		d.radius = s[16];
		d.halfLength = s[17];
		if (double(d.axis) != s[15] || d.axis < 0 || d.axis > 2) {
			set_error("%s: bodies[%d].shape.axis: expected 0, 1 or 2, got %g", fn, b, s[15]);
			return false;
		}
		if (!(d.radius > 0)) {
			set_error("%s: bodies[%d].shape.radius: expected > 0 m, got %g", fn, b, d.radius);
			return false;
		}
		if (!(d.halfLength >= 0)) {
			set_error("%s: bodies[%d].shape.halfLength: expected >= 0 m, got %g", fn, b, d.halfLength);
			return false;
		}
	} else if (s[BW_BODY_SHAPE] == 1) {
		d.halfExtents = btVector3(s[15], s[16], s[17]);
		for (int k = 0; k < 3; k++)
			if (!(d.halfExtents[k] > 0)) {
				set_error("%s: bodies[%d].shape.halfExtents[%d]: expected > 0 m, got %g", fn, b, k, d.halfExtents[k]);
				return false;
			}
	} else {
		set_error("%s: bodies[%d].shape: expected 0 (capsule) or 1 (box), got %g", fn, b, s[BW_BODY_SHAPE]);
		return false;
	}
	d.support = (int(s[BW_BODY_FLAGS]) & 1) != 0;
	(void)count;
	return true;
}

}  // namespace bw

using namespace bw;

BW_EXPORT int bw_version(void) { return 1; }
BW_EXPORT const char *bw_last_error(void) { return g_error; }
BW_EXPORT double bw_heap_used(void) {
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 33))
	return double(mallinfo2().uordblks);
#else
	return double(mallinfo().uordblks);
#endif
}
BW_EXPORT void *bw_malloc(int bytes) { return bytes > 0 ? std::malloc(size_t(bytes)) : nullptr; }
BW_EXPORT void bw_free(void *p) { std::free(p); }

BW_EXPORT int bw_world_create(void) {
	World *w = new World();
	if (!w) {
		set_error("bw_world_create: out of memory");
		return 0;
	}
	world_init(w);
	int h = g_worlds.add(w);
	if (!h) {
		world_free(w);
		delete w;
		set_error("bw_world_create: too many live worlds (64)");
		return 0;
	}
	w->handle = h;
	return h;
}

BW_EXPORT int bw_character_destroy(int h);

BW_EXPORT int bw_world_destroy(int h) {
	World *w = world_of(h, "bw_world_destroy");
	if (!w) return BW_ERROR;
	while (w->charCount > 0) bw_character_destroy(w->chars[w->charCount - 1]->handle);
	world_free(w);
	g_worlds.remove(h);
	delete w;
	return BW_OK;
}

BW_EXPORT int bw_world_set_param(int h, int param, double v) {
	const char *fn = "bw_world_set_param";
	World *w = world_of(h, fn);
	if (!w) return BW_ERROR;
	if (param < 0 || param >= BW_W_PARAM_COUNT || param == BW_W_TIME) {
		set_error("%s: param %d is not a settable world parameter", fn, param);
		return BW_ERROR;
	}
	if (!std::isfinite(v)) {
		set_error("%s: param %d: expected a finite number, got %g", fn, param, v);
		return BW_ERROR;
	}
	if (param == BW_W_CONTACT_MASS && v != 0 && v != 1) {
		set_error("%s: contactMass: expected 0 (the foot's own) or 1 (articulated), got %g", fn, v);
		return BW_ERROR;
	}
	if (param == BW_W_TANGENT_RATIO && !(v > 0 && v <= 1)) {
		set_error("%s: tangentRatio: expected a ratio in (0, 1], got %g", fn, v);
		return BW_ERROR;
	}
	if (param == BW_W_DT && !(v > 0 && v <= 0.05)) {
		set_error("%s: dt: expected a time step in (0, 0.05] s, got %g", fn, v);
		return BW_ERROR;
	}
	if (param >= BW_W_FRICTION && param <= BW_W_MAX_ANGULAR_SPEED && v < 0) {
		set_error("%s: param %d: expected >= 0, got %g", fn, param, v);
		return BW_ERROR;
	}
	if ((param == BW_W_FOOT_STIFFNESS || param == BW_W_BODY_STIFFNESS) && !(v > 0)) {
		set_error("%s: param %d (a ground stiffness): expected > 0, got %g", fn, param, v);
		return BW_ERROR;
	}
	w->params[param] = v;
	return BW_OK;
}

BW_EXPORT double bw_world_get_param(int h, int param) {
	World *w = world_of(h, "bw_world_get_param");
	if (!w || param < 0 || param >= BW_W_PARAM_COUNT) return NAN;
	if (param == BW_W_TIME) return w->time;
	return w->params[param];
}

BW_EXPORT int bw_world_step(int h, int substeps) {
	const char *fn = "bw_world_step";
	World *w = world_of(h, fn);
	if (!w) return BW_ERROR;
	if (w->diverged) {
		set_error("%s: the world diverged in an earlier step; restore a snapshot first", fn);
		return BW_ERROR;
	}
	if (substeps < 0 || substeps > 1000000) {
		set_error("%s: substeps: expected 0 to 1000000, got %d", fn, substeps);
		return BW_ERROR;
	}
	return world_step(w, substeps);
}

BW_EXPORT int bw_world_contact_count(int h) {
	World *w = world_of(h, "bw_world_contact_count");
	return w ? int(w->contacts.size() / BW_CONTACT_STRIDE) : BW_ERROR;
}

BW_EXPORT const double *bw_world_contacts(int h) {
	World *w = world_of(h, "bw_world_contacts");
	return w ? w->contacts.data() : nullptr;
}

BW_EXPORT int bw_world_snapshot_size(int h) {
	World *w = world_of(h, "bw_world_snapshot_size");
	return w ? world_snapshot_size(w) : BW_ERROR;
}

BW_EXPORT int bw_world_snapshot(int h, double *out) {
	World *w = world_of(h, "bw_world_snapshot");
	if (!w) return BW_ERROR;
	if (w->diverged) {
		set_error("bw_world_snapshot: the world diverged; its state is not worth keeping");
		return BW_ERROR;
	}
	world_snapshot(w, out);
	return BW_OK;
}

BW_EXPORT int bw_world_restore(int h, const double *in) {
	World *w = world_of(h, "bw_world_restore");
	if (!w) return BW_ERROR;
	return world_restore(w, in) ? BW_OK : BW_ERROR;
}

BW_EXPORT int bw_character_create(int wh, const double *bodies, int count) {
	const char *fn = "bw_character_create";
	World *w = world_of(wh, fn);
	if (!w) return 0;
	if (count < 1 || count > kMaxBodies) {
		set_error("%s: body count: expected 1 to %d, got %d", fn, kMaxBodies, count);
		return 0;
	}
	if (w->charCount >= kMaxCharacters) {
		set_error("%s: the world already holds %d characters, the most it can", fn, kMaxCharacters);
		return 0;
	}
	BodyDef defs[kMaxBodies];
	for (int b = 0; b < count; b++)
		if (!read_body(bodies + b * BW_BODY_STRIDE, b, count, defs[b])) return 0;
	Character *c = new Character();
	if (!c) {
		set_error("%s: out of memory", fn);
		return 0;
	}
	int h = g_chars.add(c);
	if (!h) {
		delete c;
		set_error("%s: too many live characters (256)", fn);
		return 0;
	}
	c->handle = h;
	character_build(c, w, defs, count);
	w->chars[w->charCount++] = c;
	return h;
}

BW_EXPORT int bw_character_destroy(int h) {
	Character *c = char_of(h, "bw_character_destroy");
	if (!c) return BW_ERROR;
	World *w = c->world;
	int k = 0;
	for (int i = 0; i < w->charCount; i++)
		if (w->chars[i] != c) w->chars[k++] = w->chars[i];
	w->charCount = k;
	character_free(c);
	g_chars.remove(h);
	delete c;
	return BW_OK;
}

BW_EXPORT int bw_character_body_count(int h) {
	Character *c = char_of(h, "bw_character_body_count");
	return c ? c->bodyCount : BW_ERROR;
}

BW_EXPORT int bw_character_set_param(int h, int param, double v) {
	const char *fn = "bw_character_set_param";
	Character *c = char_of(h, fn);
	if (!c) return BW_ERROR;
	if (!std::isfinite(v)) {
		set_error("%s: param %d: expected a finite number, got %g", fn, param, v);
		return BW_ERROR;
	}
	switch (param) {
		case BW_C_KP:
		case BW_C_KV:
		case BW_C_MAX_TORQUE:
			if (v < 0) {
				set_error("%s: %s: expected >= 0, got %g", fn, param == BW_C_KP ? "kp" : param == BW_C_KV ? "kv" : "maxTorque", v);
				return BW_ERROR;
			}
			if (param == BW_C_KP) c->kp = v;
			else if (param == BW_C_KV) c->kv = v;
			else c->maxTorque = v;
			return BW_OK;
		case BW_C_PASSIVE: c->passive = v != 0; return BW_OK;
		case BW_C_SELF_COLLISION: c->selfCollision = v != 0; return BW_OK;
		case BW_C_INERTIA_MODE:
			if (v != 0 && v != 1) {
				set_error("%s: inertiaMode: expected 0 (body) or 1 (subtree), got %g", fn, v);
				return BW_ERROR;
			}
			c->inertiaMode = int(v);
			return BW_OK;
		case BW_C_ROOT_FIXED:
			c->rootFixed = v != 0;
			c->mb->setFixedBase(c->rootFixed);
			if (c->rootFixed) {
				c->mb->setBaseVel(btVector3(0, 0, 0));
				c->mb->setBaseOmega(btVector3(0, 0, 0));
				character_kinematics(c);
			}
			return BW_OK;
		default: set_error("%s: param %d is not a character parameter", fn, param); return BW_ERROR;
	}
}

BW_EXPORT double bw_character_get_param(int h, int param) {
	Character *c = char_of(h, "bw_character_get_param");
	if (!c) return NAN;
	switch (param) {
		case BW_C_KP: return c->kp;
		case BW_C_KV: return c->kv;
		case BW_C_PASSIVE: return c->passive ? 1 : 0;
		case BW_C_INERTIA_MODE: return c->inertiaMode;
		case BW_C_ROOT_FIXED: return c->rootFixed ? 1 : 0;
		case BW_C_MAX_TORQUE: return c->maxTorque;
		case BW_C_SELF_COLLISION: return c->selfCollision ? 1 : 0;
		default: return NAN;
	}
}

BW_EXPORT int bw_character_set_state(int h, const double *pose, const double *vel) {
	const char *fn = "bw_character_set_state";
	Character *c = char_of(h, fn);
	if (!c) return BW_ERROR;
	const int joints = c->bodyCount - 1;
	if (!pose) {
		set_error("%s: pose: null pointer", fn);
		return BW_ERROR;
	}
	if (!check_finite(pose, 7 + 4 * joints, fn, "pose")) return BW_ERROR;
	if (vel && !check_finite(vel, 6 + 3 * joints, fn, "velocity")) return BW_ERROR;
	if (!check_quats(pose, 1 + joints, 3, fn, "pose")) return BW_ERROR;
	character_set_state(c, pose, vel);
	c->world->diverged = false;
	return BW_OK;
}

static bool readable(Character *c, const char *fn) {
	if (c->world->diverged) {
		set_error("%s: the world diverged; restore a snapshot before reading its state", fn);
		return false;
	}
	return true;
}

BW_EXPORT int bw_character_read_state(int h, double *pose, double *vel) {
	const char *fn = "bw_character_read_state";
	Character *c = char_of(h, fn);
	if (!c || !readable(c, fn)) return BW_ERROR;
	character_read_state(c, pose, vel);
	return BW_OK;
}

BW_EXPORT int bw_character_read_bodies(int h, double *out) {
	const char *fn = "bw_character_read_bodies";
	Character *c = char_of(h, fn);
	if (!c || !readable(c, fn)) return BW_ERROR;
	character_read_bodies(c, out);
	return BW_OK;
}

BW_EXPORT int bw_character_set_targets(int h, const double *q) {
	const char *fn = "bw_character_set_targets";
	Character *c = char_of(h, fn);
	if (!c) return BW_ERROR;
	const int joints = c->bodyCount - 1;
	if (!check_finite(q, 4 * joints, fn, "targets") || !check_quats(q, joints, 0, fn, "targets")) return BW_ERROR;
	for (int j = 0; j < joints; j++) {
		c->target[j] = btQuaternion(q[4 * j], q[4 * j + 1], q[4 * j + 2], q[4 * j + 3]);
		c->target[j].normalize();
	}
	return BW_OK;
}

BW_EXPORT int bw_character_set_target_velocities(int h, const double *w) {
	const char *fn = "bw_character_set_target_velocities";
	Character *c = char_of(h, fn);
	if (!c) return BW_ERROR;
	const int joints = c->bodyCount - 1;
	if (!check_finite(w, 3 * joints, fn, "velocities")) return BW_ERROR;
	for (int j = 0; j < joints; j++) c->targetVel[j] = btVector3(w[3 * j], w[3 * j + 1], w[3 * j + 2]);
	return BW_OK;
}

BW_EXPORT int bw_character_set_gain_scales(int h, const double *s) {
	const char *fn = "bw_character_set_gain_scales";
	Character *c = char_of(h, fn);
	if (!c) return BW_ERROR;
	const int joints = c->bodyCount - 1;
	if (!check_finite(s, joints, fn, "gainScales")) return BW_ERROR;
	for (int j = 0; j < joints; j++)
		if (s[j] < 0) {
			set_error("%s: gainScales[%d]: expected >= 0, got %g", fn, j, s[j]);
			return BW_ERROR;
		}
	for (int j = 0; j < joints; j++) c->gainScale[j] = s[j];
	return BW_OK;
}

BW_EXPORT int bw_character_read_torques(int h, double *out) {
	Character *c = char_of(h, "bw_character_read_torques");
	if (!c) return BW_ERROR;
	for (int j = 0; j < c->bodyCount - 1; j++) {
		out[3 * j] = c->torque[j].x();
		out[3 * j + 1] = c->torque[j].y();
		out[3 * j + 2] = c->torque[j].z();
	}
	return BW_OK;
}

BW_EXPORT int bw_character_set_root_target(int h, const double *t, double omega, double zeta) {
	const char *fn = "bw_character_set_root_target";
	Character *c = char_of(h, fn);
	if (!c) return BW_ERROR;
	if (!check_finite(t, 13, fn, "target") || !check_quats(t, 1, 3, fn, "target")) return BW_ERROR;
	if (!(std::isfinite(omega) && omega >= 0)) {
		set_error("%s: omega: expected a finite number >= 0 rad/s, got %g", fn, omega);
		return BW_ERROR;
	}
	if (!(std::isfinite(zeta) && zeta >= 0)) {
		set_error("%s: zeta: expected a finite number >= 0, got %g", fn, zeta);
		return BW_ERROR;
	}
	character_set_root_target(c, t, omega, zeta);
	return BW_OK;
}

static int apply_load(int h, int body, const double *pv, bool impulse) {
	const char *fn = impulse ? "bw_character_apply_impulse" : "bw_character_apply_force";
	Character *c = char_of(h, fn);
	if (!c) return BW_ERROR;
	if (body < 0 || body >= c->bodyCount) {
		set_error("%s: body: expected 0 to %d, got %d", fn, c->bodyCount - 1, body);
		return BW_ERROR;
	}
	if (!check_finite(pv, 6, fn, "pointAndVector")) return BW_ERROR;
	character_apply_point_load(c, body, btVector3(pv[0], pv[1], pv[2]), btVector3(pv[3], pv[4], pv[5]), impulse);
	return BW_OK;
}

BW_EXPORT int bw_character_apply_impulse(int h, int body, const double *pv) { return apply_load(h, body, pv, true); }
BW_EXPORT int bw_character_apply_force(int h, int body, const double *pv) { return apply_load(h, body, pv, false); }
