// The options that say where a command's face comes from (fit/face_source.h):
// --face, --photo and --points, the same for `render`, `show`, `fit`, `track`, `view`.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "fit/face_source.h"

namespace facsimile::app {

// --face, --photo and --points on `command` (--face excludes the other two).
// `defaultFace` says what a command uses when neither --face nor --photo is given.
void addFaceSourceOptions(CLI::App& command, fit::FaceSource& options,
                          const std::string& defaultFace = "the generic face");

}  // namespace facsimile::app
