#!/usr/bin/env bash
# Burst's set-up, run by `npm start`, `npm test`, `npm run build` and `npm run bench` before they
# do anything else. Each step checks whether it is already done and skips itself, so a second run
# takes a second or two.
#
#   1. System packages: Debian's emscripten and node-acorn (the wasm build) and chromium (the
#      browser tests). Installed with apt-get when run as root on Debian; elsewhere, a stop with
#      the exact list to install.
#   2. npm dependencies, from package-lock.json (npm ci), redone when the lock file changes.
#   3. The wasm build (wasm/build.sh), which skips itself when its sources and flags are unchanged.
set -euo pipefail
cd "$(dirname "$0")/.."

say() { printf 'burst setup: %s\n' "$*" >&2; }

# --- 1. system packages -------------------------------------------------------------------------
missing=()
command -v em++ >/dev/null 2>&1 || missing+=(emscripten)
[ -d /usr/share/nodejs/acorn ] || missing+=(node-acorn)
[ -x /usr/bin/chromium ] || missing+=(chromium)

if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1 && [ -r /etc/debian_version ]; then
    say "installing Debian packages: ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq >&2
    apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
  else
    say "missing system packages: ${missing[*]}"
    say "on Debian 12 or Ubuntu, install them with:"
    say "  sudo apt-get install --no-install-recommends ${missing[*]}"
    say "(emscripten 3.1.6 and node-acorn build the wasm physics; chromium runs the browser tests)"
    exit 1
  fi
fi

# --- 2. npm dependencies ------------------------------------------------------------------------
lock_hash=$(sha256sum package-lock.json | cut -d' ' -f1)
stamp=node_modules/.burst-lock.sha256
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$lock_hash" ]; then
  say "installing npm dependencies (npm ci)"
  npm ci --no-audit --no-fund --loglevel=error >&2
  printf '%s\n' "$lock_hash" > "$stamp"
fi

# --- 3. wasm ------------------------------------------------------------------------------------
if [ -f wasm/build.sh ]; then
  bash wasm/build.sh >&2
fi
