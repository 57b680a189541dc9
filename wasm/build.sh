#!/usr/bin/env bash
# Builds Burst's physics module from source:
#   wasm/dist/burst_physics.wasm        (Debian's em++, standalone wasm, loaded by src/core/physics)
#   wasm/dist/native/burst_bench        (g++ -O3, the same C++ driven by the benchmark; with --native)
#
# Usage: bash wasm/build.sh [--native | --all] [--force]
#   (default) the wasm module only; --native the native bench driver only; --all both.
#
# Bullet comes from Debian's source package, version and checksum pinned below, unpacked into
# wasm/.cache/. Only LinearMath, BulletCollision and BulletDynamics (Featherstone included) are
# compiled. A stamp (hash of our sources, this script, the flags and the compiler version) skips
# a build whose inputs have not changed. Progress goes to stderr; failure exits non-zero.
set -euo pipefail

BULLET_PKG_VERSION="3.24+dfsg-2"
BULLET_ORIG="bullet_3.24+dfsg.orig.tar.xz"
BULLET_SHA256="43c1edae2024ba18bb5d7bfd3bb2394b066a79151a29789504a2d8efcdc333d7"
BULLET_DIR_NAME="bullet3-3.24"

# Pinned flags, chosen with bench/physics.bench.ts (interleaved runs, this machine, 2 cores shared):
# - double precision: the penalty contacts and the momentum checks want it; single precision with
#   -msse (Bullet's SSE paths through emscripten's SIMD translation) was not faster (11.6-12.3 us
#   against 10.7-11.3 us per substep).
# - wasm: -msimd128 -flto: LTO inlines across Bullet and our code, about 3-5 % faster; -O2 and
#   dropping -msimd128 were no faster. -fno-math-errno changed nothing in the wasm.
# - native: plain -O3 (the reference the benchmark compares against).
COMMON_FLAGS="-O3 -DBT_USE_DOUBLE_PRECISION -DBT_NO_PROFILE=1 -DNDEBUG -fno-exceptions -std=c++17"
WASM_FLAGS="$COMMON_FLAGS -msimd128 -flto"
WASM_LINK_FLAGS="-flto -sSTANDALONE_WASM --no-entry -sALLOW_MEMORY_GROWTH=1 -sINITIAL_MEMORY=16777216 -sTOTAL_STACK=1048576 -sFILESYSTEM=0 -sEXPORTED_FUNCTIONS=_malloc,_free"
NATIVE_FLAGS="$COMMON_FLAGS"

# Burst's one change to Bullet: a hook in the articulated-body algorithm that adds a per-link 3x3
# matrix (pointed to by the link's m_userPtr) to a spherical joint's D = S^T I^A S before it is
# inverted. With D + dt * B + dt^2 * K the algorithm solves (M + dt B + dt^2 K) qdd = tau, which
# makes the PD servo's damping and stiffness implicit (stable at any gain); see bw_character.cpp.
BULLET_HOOK_ANCHOR='const btMatrix3x3 D3x3(D[0], D[1], D[2], D[3], D[4], D[5], D[6], D[7], D[8]);'
BULLET_HOOK='if (m_links[i].m_userPtr) { const btScalar *bwExtraD = static_cast<const btScalar *>(m_links[i].m_userPtr); for (int bwK = 0; bwK < 9; bwK++) D[bwK] += bwExtraD[bwK]; }  /* burst hook */'

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
CACHE="$HERE/.cache"
DIST="$HERE/dist"
SRC="$HERE/src"
BULLET="$CACHE/$BULLET_DIR_NAME/src"

log() { echo "burst wasm/build.sh: $*" >&2; }
die() { echo "burst wasm/build.sh: error: $*" >&2; exit 1; }

want_wasm=1 want_native=0 force=0
for arg in "$@"; do
	case "$arg" in
		--native) want_wasm=0; want_native=1 ;;
		--all) want_wasm=1; want_native=1 ;;
		--force) force=1 ;;
		-h|--help) sed -n 2,12p "$0"; exit 0 ;;
		*) die "unknown argument '$arg' (expected --native, --all or --force)" ;;
	esac
done

export NODE_PATH="${NODE_PATH:-/usr/share/nodejs}"
mkdir -p "$CACHE" "$DIST"

fetch_bullet() {
	if [ -f "$CACHE/$BULLET_ORIG" ] && echo "$BULLET_SHA256  $CACHE/$BULLET_ORIG" | sha256sum -c --status; then
		return
	fi
	command -v apt-get >/dev/null || die "apt-get not found: cannot fetch Debian's bullet source package"
	log "fetching Debian source package bullet $BULLET_PKG_VERSION"
	local tmp
	tmp="$(mktemp -d)"
	trap 'rm -rf "$tmp"' RETURN
	mkdir -p "$tmp/parts" "$tmp/lists/partial" "$tmp/cache/archives/partial"
	# The deb-src entries are this machine's own apt sources with "deb" turned into "deb-src".
	local n=0 f
	for f in /etc/apt/sources.list.d/*.sources; do
		[ -f "$f" ] || continue
		sed -E 's/^Types:.*$/Types: deb-src/' "$f" >"$tmp/parts/src$n.sources"
		n=$((n + 1))
	done
	if [ -f /etc/apt/sources.list ]; then
		grep -E '^deb ' /etc/apt/sources.list | sed -E 's/^deb /deb-src /' >"$tmp/parts/src.list" || true
	fi
	local opts=(-o "Dir::Etc::SourceList=/dev/null" -o "Dir::Etc::SourceParts=$tmp/parts"
		-o "Dir::State::Lists=$tmp/lists" -o "Dir::Cache=$tmp/cache" -o "APT::Sandbox::User=root")
	apt-get "${opts[@]}" -qq update >&2 || die "apt-get update of the deb-src lists failed"
	(cd "$CACHE" && apt-get "${opts[@]}" -qq source --download-only "bullet=$BULLET_PKG_VERSION" >&2) ||
		die "apt-get source bullet=$BULLET_PKG_VERSION failed"
	echo "$BULLET_SHA256  $CACHE/$BULLET_ORIG" | sha256sum -c --status ||
		die "$BULLET_ORIG: SHA-256 does not match the pinned $BULLET_SHA256"
}

unpack_bullet() {
	if [ -f "$CACHE/$BULLET_DIR_NAME/.unpacked-$BULLET_SHA256-$(echo "$BULLET_HOOK" | sha256sum | cut -c1-12)" ]; then return; fi
	log "unpacking $BULLET_ORIG"
	rm -rf "${CACHE:?}/$BULLET_DIR_NAME"
	tar -xJf "$CACHE/$BULLET_ORIG" -C "$CACHE" || die "cannot unpack $BULLET_ORIG"
	[ -d "$BULLET/BulletDynamics/Featherstone" ] || die "$BULLET_ORIG has no src/BulletDynamics/Featherstone"
	local mb="$BULLET/BulletDynamics/Featherstone/btMultiBody.cpp"
	[ "$(grep -cF "$BULLET_HOOK_ANCHOR" "$mb")" = 1 ] || die "btMultiBody.cpp: the hook's anchor line is not there exactly once"
	BW_HOOK="$BULLET_HOOK" BW_ANCHOR="$BULLET_HOOK_ANCHOR" perl -0pi -e 's/^(\s*)\Q$ENV{BW_ANCHOR}\E/$1$ENV{BW_HOOK}\n$1$ENV{BW_ANCHOR}/m' "$mb"
	[ "$(grep -cF 'burst hook' "$mb")" = 1 ] || die "btMultiBody.cpp: the hook did not apply"
	touch "$CACHE/$BULLET_DIR_NAME/.unpacked-$BULLET_SHA256-$(echo "$BULLET_HOOK" | sha256sum | cut -c1-12)"
}

# stamp NAME COMPILER FLAGS...: prints the hash of everything that goes into a build.
stamp_of() {
	{
		echo "$BULLET_SHA256 $BULLET_HOOK"
		echo "$*"
		"$2" --version 2>&1 | head -n 1
		cat "$HERE/build.sh" "$SRC"/*.cpp "$SRC"/*.h
		[ "$1" = native ] && cat "$HERE/bench/"*.cpp
		true
	} | sha256sum | cut -d' ' -f1
}

# compile_bullet TAG COMPILER FLAGS: the three unity files of Bullet, objects cached by flags hash.
compile_bullet() {
	local tag="$1" cxx="$2" flags="$3"
	local key
	key="$(echo "$cxx $flags $BULLET_SHA256 $BULLET_HOOK" | sha256sum | cut -c1-16)"
	local obj="$CACHE/obj-$tag-$key"
	mkdir -p "$obj"
	local units=(btLinearMathAll btBulletCollisionAll btBulletDynamicsAll) pids=() u
	for u in "${units[@]}"; do
		if [ ! -f "$obj/$u.o" ]; then
			log "[$tag] compiling Bullet $u.cpp"
			# shellcheck disable=SC2086
			("$cxx" $flags -I"$BULLET" -w -c "$BULLET/$u.cpp" -o "$obj/$u.o.tmp" && mv "$obj/$u.o.tmp" "$obj/$u.o") &
			pids+=($!)
			# Two cores are shared: at most two compilers at once.
			if [ "${#pids[@]}" -ge 2 ]; then wait "${pids[0]}" || die "[$tag] Bullet compile failed"; pids=("${pids[@]:1}"); fi
		fi
	done
	for p in "${pids[@]}"; do wait "$p" || die "[$tag] Bullet compile failed"; done
	BULLET_OBJS=("$obj/btLinearMathAll.o" "$obj/btBulletCollisionAll.o" "$obj/btBulletDynamicsAll.o")
}

build_wasm() {
	command -v em++ >/dev/null || die "em++ not found (Debian's emscripten package provides it)"
	local out="$DIST/burst_physics.wasm" st
	st="$(stamp_of wasm em++ "$WASM_FLAGS" "$WASM_LINK_FLAGS")"
	if [ "$force" = 0 ] && [ -f "$out" ] && [ "$(cat "$DIST/.stamp-wasm" 2>/dev/null)" = "$st" ]; then
		log "wasm up to date ($out)"
		return
	fi
	compile_bullet wasm em++ "$WASM_FLAGS"
	log "[wasm] compiling and linking our sources"
	# shellcheck disable=SC2086
	em++ $WASM_FLAGS $WASM_LINK_FLAGS -I"$BULLET" -I"$SRC" "$SRC"/*.cpp "${BULLET_OBJS[@]}" -o "$DIST/burst_physics.tmp.wasm" ||
		die "[wasm] link failed"
	mv "$DIST/burst_physics.tmp.wasm" "$out"
	echo "$st" >"$DIST/.stamp-wasm"
	log "wrote $out ($(stat -c %s "$out") bytes)"
}

build_native() {
	command -v g++ >/dev/null || die "g++ not found"
	mkdir -p "$DIST/native"
	local out="$DIST/native/burst_bench" st
	st="$(stamp_of native g++ "$NATIVE_FLAGS")"
	if [ "$force" = 0 ] && [ -f "$out" ] && [ "$(cat "$DIST/native/.stamp" 2>/dev/null)" = "$st" ]; then
		log "native up to date ($out)"
		return
	fi
	compile_bullet native g++ "$NATIVE_FLAGS"
	log "[native] compiling and linking our sources and the bench driver"
	# shellcheck disable=SC2086
	g++ $NATIVE_FLAGS -I"$BULLET" -I"$SRC" "$SRC"/*.cpp "$HERE/bench/"*.cpp "${BULLET_OBJS[@]}" -o "$out.tmp" ||
		die "[native] link failed"
	mv "$out.tmp" "$out"
	echo "$st" >"$DIST/native/.stamp"
	log "wrote $out"
}

fetch_bullet
unpack_bullet
[ "$want_wasm" = 1 ] && build_wasm
[ "$want_native" = 1 ] && build_native
exit 0
