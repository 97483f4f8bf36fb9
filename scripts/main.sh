#!/usr/bin/env bash
# The README's first command: install what is missing, build, run the main job on
# the built-in input (for now the GPU-vs-CPU flow comparison on a pair of known motion).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
build/facsimile flowcmp
