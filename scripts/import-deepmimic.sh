#!/usr/bin/env bash
# Builds the shipped motion library, public/motions/deepmimic.burstlib, from the DeepMimic humanoid
# clips in pybullet 3.2.7's pybullet_data/data/motions, and records pybullet's own forward
# kinematics for a few frames into tests/fixtures/deepmimic-reference.json (the FK reference test).
#
#   npm run import:deepmimic            (needs python3 with pip; the result is committed, so users
#                                        of Burst never need Python)
#
# pybullet==3.2.7 (and numpy 2, which pybullet 3.2.7's module imports; the results do not depend on
# it) are installed with pip into a temporary directory that is removed afterwards; nothing is
# installed system-wide. To use wheels already on disk instead of fetching them, set PYBULLET_WHEEL
# (and optionally NUMPY_WHEEL) to their paths. Running it twice gives byte-identical output.
set -euo pipefail
cd "$(dirname "$0")/.."

say() { printf 'import-deepmimic: %s\n' "$*" >&2; }

PY=${PYTHON:-python3}
command -v "$PY" >/dev/null 2>&1 || { say "needs python3 (set PYTHON to another interpreter)"; exit 1; }
"$PY" -m pip --version >/dev/null 2>&1 || { say "needs pip for $PY (python3 -m ensurepip --user, or the python3-pip package)"; exit 1; }

tmp=$(mktemp -d "${TMPDIR:-/tmp}/burst-deepmimic.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
target="$tmp/py"

if [ -n "${PYBULLET_WHEEL:-}" ]; then
  say "installing $PYBULLET_WHEEL into a temporary directory"
  "$PY" -m pip install --quiet --disable-pip-version-check --no-deps --target "$target" "$PYBULLET_WHEEL"
  if [ -n "${NUMPY_WHEEL:-}" ]; then
    "$PY" -m pip install --quiet --disable-pip-version-check --no-deps --target "$target" "$NUMPY_WHEEL"
  else
    "$PY" -m pip install --quiet --disable-pip-version-check --target "$target" 'numpy>=2'
  fi
else
  say "installing pybullet==3.2.7 with pip into a temporary directory"
  "$PY" -m pip install --quiet --disable-pip-version-check --target "$target" 'pybullet==3.2.7' 'numpy>=2'
fi

version=$(PYTHONPATH="$target" "$PY" -c 'import importlib.metadata as m; print(m.version("pybullet"))' 2>/dev/null)
[ "$version" = "3.2.7" ] || { say "expected pybullet 3.2.7, got '$version'"; exit 1; }
motions="$target/pybullet_data/data/motions"
[ -d "$motions" ] || { say "no pybullet_data/data/motions in the installed package"; exit 1; }

say "recording pybullet's forward kinematics of reference frames"
mkdir -p tests/fixtures
# A few frames of a few clips, including humanoid3d_roll frame 45, where the chest bends most (75 deg).
PYTHONPATH="$target" "$PY" scripts/deepmimic_reference.py "$motions" tests/fixtures/deepmimic-reference.json \
  humanoid3d_walk:0 humanoid3d_walk:20 humanoid3d_run:12 humanoid3d_roll:45 humanoid3d_roll:90 \
  humanoid3d_backflip:14 humanoid3d_cartwheel:80 humanoid3d_getup_facedown:138 humanoid3d_kick:25 \
  humanoid3d_crawl:60 humanoid3d_dance_a:50 walker/turn_left0:10 2>&1 |
  { grep -v -e '^b3Warning' -e 'no axis element' -e 'pybullet build time' || true; } >&2

say "converting the clips"
mkdir -p public/motions
BURST_MOTIONS="$motions" npx tsx --eval '
import { importDeepMimicDir } from "./src/core/motion/deepmimic-import.ts";
import { writeLibraryFile } from "./src/core/motion/node-library.ts";
const lib = importDeepMimicDir(process.env.BURST_MOTIONS, "pybullet 3.2.7 pybullet_data/data/motions/");
writeLibraryFile("public/motions/deepmimic.burstlib", lib);
let frames = 0;
for (const c of lib.clips) frames += c.frameCount;
console.error(`import-deepmimic: wrote public/motions/deepmimic.burstlib: ${lib.clips.length} clips, ${frames} frames`);
'
cp "$target/pybullet-3.2.7.dist-info/LICENSE.txt" public/motions/LICENSE-pybullet.txt
say "done"
