// What the render tests share: a small procedural face-like mesh (so the renderer is
// tested without the generic face), a procedural texture, PNG in and out, the
// golden-image comparison, and for the window tests a child process run through the
// shell (under xvfb-run) with its output captured.
//
// Goldens live in tests/data/golden/<name>.png and were rendered on lavapipe. To
// regenerate them after an intended change to the pictures, run the render tests with
// FACSIMILE_UPDATE_GOLDEN=1 (e.g. `FACSIMILE_UPDATE_GOLDEN=1 ctest -R render_`), look
// at every changed PNG, and commit them.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core/image_rgba.h"
#include "face/face_mesh.h"

namespace facsimile::testing {

// A bumpy dome on a columns x rows grid, about as big as the generic face (x in
// ±0.75, y in ±1, z up to ~0.6 at a nose bump), counter-clockwise from +z, uvs over
// the grid with (0,0) at the top left, and Parts by region: eyeballs, brows, a nose,
// lips around a dark mouth interior, skin elsewhere.
face::FaceMesh bumpyFace(int columns = 24, int rows = 32);

// A texture that shows orientation: a checker of `cells` per side over a gradient
// (red grows to the right, green downwards), so flips and transposes show.
ImageRGBA checkerTexture(int size = 256, int cells = 8);

ImageRGBA readPng(const std::string& path);
void writePng(const std::string& path, const ImageRGBA& image);

// Compares `image` with tests/data/golden/<name>.png: per channel, the mean absolute
// difference at most 1/255 and the 99th percentile at most 8/255. On failure the
// rendered image and an amplified difference image are written to the test temp
// folder and their paths are in the message. With FACSIMILE_UPDATE_GOLDEN=1 the
// golden is (re)written from `image` instead.
::testing::AssertionResult matchesGolden(const ImageRGBA& image, const std::string& name);

struct ChildResult {
  int exitCode = -1;
  std::string out, err;
};

// Runs `command` through the shell in `dir`, capturing stdout and stderr (in
// dir/stdout.txt and dir/stderr.txt).
ChildResult shell(const std::filesystem::path& dir, const std::string& command);
// An empty folder of this name (and the test process's id) in the test temp folder.
std::filesystem::path freshDir(const std::string& name);

inline constexpr const char* kXvfbRun = "/usr/bin/xvfb-run";

}  // namespace facsimile::testing
