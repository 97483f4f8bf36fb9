#!/usr/bin/env bash
# The README's second command: install what is missing, build, run the main job, then
# the whole test suite (GPU tests on lavapipe with the validation layer on), then the
# suite again built with ASan and UBSan and each parser fuzzed (scripts/sanitize.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/main.sh
ctest --test-dir build --output-on-failure --timeout 1500 -j "$(nproc)"
scripts/sanitize.sh
