// Where a command's face comes from: the generic face with its own skin texture (the
// default), a .glb written by `facsimile fit` (--face), or a frontal photo fitted on
// the spot (--photo, with --points or the cascades). The same options and the same
// loading for `render`, `show` and `fit`, so each reads a face alike.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "core/image_rgba.h"
#include "face/action_units.h"
#include "face/face_mesh.h"

namespace facsimile::app {

struct FaceSourceOptions {
  std::string face;    // --face face.glb
  std::string photo;   // --photo P
  std::string points;  // --points F.pts (with --photo)
};

// --face, --photo and --points on `command` (--face excludes the other two).
// `defaultFace` says what a command uses when neither --face nor --photo is given.
void addFaceSourceOptions(CLI::App& command, FaceSourceOptions& options,
                          const std::string& defaultFace = "the generic face");

struct FaceAssets {
  face::FaceMesh mesh;
  face::AuBasis basis;
  ImageRGBA texture;
  std::string description;  // one line: where the face came from
};

// The generic face fitted to `photo` (points from `points` or, empty, the cascades).
FaceAssets fitPhoto(const std::string& photo, const std::string& points);
// As the options say; InputError naming the file for anything unreadable.
FaceAssets loadFace(const FaceSourceOptions& options);

}  // namespace facsimile::app
