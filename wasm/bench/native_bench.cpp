// The native side of bench/physics.bench.ts: the same C API and the same scenario as the wasm run,
// built with g++ -O3 (wasm/build.sh --native).
//
// Input (stdin): whitespace-separated numbers:
//   bodyCount, warmupSubsteps, timedSubsteps, chunk (substeps per step call), repeats, paramCount,
//   paramCount pairs (world param id, value), kp, kv,
//   bodyCount * BW_BODY_STRIDE body numbers, pose (7 + 4 * joints), targets (4 * joints),
//   gain scales (joints)
// Output (stdout): one JSON object: {"usPerStep": [per repeat], "pose": [final pose of the last repeat]}.
#include <chrono>
#include <cstdio>
#include <vector>

#include "burst_physics.h"

static bool read_numbers(std::vector<double> &out, size_t n) {
	for (size_t i = 0; i < n; i++) {
		double v;
		if (std::scanf("%lf", &v) != 1) return false;
		out.push_back(v);
	}
	return true;
}

static int fail(const char *what) {
	std::fprintf(stderr, "burst_bench: %s: %s\n", what, bw_last_error());
	return 1;
}

int main() {
	std::vector<double> head;
	if (!read_numbers(head, 6)) return std::fprintf(stderr, "burst_bench: stdin: expected the 6 header numbers\n"), 2;
	const int bodies = int(head[0]), warmup = int(head[1]), timed = int(head[2]), chunk = int(head[3]),
	          repeats = int(head[4]), params = int(head[5]);
	if (chunk < 1 || timed % chunk != 0) return std::fprintf(stderr, "burst_bench: chunk must divide the timed substeps\n"), 2;
	const int joints = bodies - 1;
	std::vector<double> pv, gains, def, pose, targets, scales;
	if (!read_numbers(pv, size_t(2 * params)) || !read_numbers(gains, 2) ||
	    !read_numbers(def, size_t(bodies * BW_BODY_STRIDE)) || !read_numbers(pose, size_t(7 + 4 * joints)) ||
	    !read_numbers(targets, size_t(4 * joints)) || !read_numbers(scales, size_t(joints))) {
		std::fprintf(stderr, "burst_bench: stdin: the scenario is short\n");
		return 2;
	}
	std::vector<double> us;
	std::vector<double> finalPose(pose.size());
	for (int r = 0; r < repeats; r++) {
		int w = bw_world_create();
		if (!w) return fail("bw_world_create");
		for (int i = 0; i < params; i++)
			if (bw_world_set_param(w, int(pv[2 * i]), pv[2 * i + 1]) < 0) return fail("bw_world_set_param");
		int c = bw_character_create(w, def.data(), bodies);
		if (!c) return fail("bw_character_create");
		if (bw_character_set_param(c, BW_C_KP, gains[0]) < 0 || bw_character_set_param(c, BW_C_KV, gains[1]) < 0)
			return fail("bw_character_set_param");
		if (bw_character_set_state(c, pose.data(), nullptr) < 0) return fail("bw_character_set_state");
		if (bw_character_set_targets(c, targets.data()) < 0) return fail("bw_character_set_targets");
		if (bw_character_set_gain_scales(c, scales.data()) < 0) return fail("bw_character_set_gain_scales");
		if (warmup > 0 && bw_world_step(w, warmup) < 0) return fail("bw_world_step");
		auto t0 = std::chrono::steady_clock::now();
		for (int k = 0; k < timed / chunk; k++)
			if (bw_world_step(w, chunk) < 0) return fail("bw_world_step");
		auto t1 = std::chrono::steady_clock::now();
		us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / timed);
		bw_character_read_state(c, finalPose.data(), nullptr);
		bw_world_destroy(w);
	}
	std::printf("{\"usPerStep\": [");
	for (size_t i = 0; i < us.size(); i++) std::printf("%s%.6g", i ? ", " : "", us[i]);
	std::printf("], \"pose\": [");
	for (size_t i = 0; i < finalPose.size(); i++) std::printf("%s%.17g", i ? ", " : "", finalPose[i]);
	std::printf("]}\n");
	return 0;
}
