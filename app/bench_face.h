// facsimile bench face [--size WxH] [--repeat N]: the 3D face's speed targets —
// deform() of the generic face (≤ 0.1 ms) and a frame rendered and read back
// (512×512 textured ≤ 5 ms on lavapipe), per render mode.
#pragma once

#include <CLI/CLI.hpp>

namespace facsimile::app {

void addFaceBench(CLI::App& bench);

}  // namespace facsimile::app
