#!/usr/bin/env bash
# Configures and builds into build/ (Release, Ninja); the CLI lands at build/facsimile.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build --parallel "$(nproc)"
