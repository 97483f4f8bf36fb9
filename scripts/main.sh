#!/usr/bin/env bash
# The README's first command: install what is missing, build, run the main job on
# the built-in input — `facsimile demo`, the closed loop: the paper's three
# sequences rendered on the 3D face, tracked, and the AUs read scored against the
# truth; every output under demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
build/facsimile demo
