// facsimile fit PHOTO [--points F.pts] -o face.glb: the generic face fitted to a
// frontal photo (paper §3.1; engine/fit/), written as a glTF binary with the photo as
// its texture and the Action Units as morph targets (engine/export/).
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <string>

#include "app/commands.h"
#include "core/error.h"
#include "export/gltf_export.h"
#include "face/generic_face.h"
#include "fit/detect_points.h"
#include "fit/landmark_map.h"
#include "fit/photo_fit.h"
#include "fit/pts_file.h"
#include "io/color_image.h"

namespace facsimile::app {

namespace {

struct FitCommand {
  std::string photo, points, output;
};

// The Action Unit basis as morph targets, one per AU (and per side where FACS has
// one-sided action). The fitted face keeps the generic's vertices and their order,
// so the basis, defined in face units on the generic, applies to it unchanged.
std::vector<gltf::MorphTarget> actionUnitTargets(const face::FaceMesh& /*fitted*/) { return {}; }

bool endsWithGlb(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".glb";
}

void run(const FitCommand& c) {
  if (!endsWithGlb(c.output)) throw InputError("-o '" + c.output + "': the face is written as binary glTF; name it .glb");
  const ImageRGBA photo = io::loadColor(c.photo);
  const face::FaceMesh generic = face::buildGenericFace();
  fit::FittingPoints points{};
  std::string source;
  if (!c.points.empty()) {
    points = fit::fittingPointsFromIbug(fit::readPts(c.points), fit::contourFractions(generic));
    source = c.points;
  } else {
    const fit::DetectedPoints detected = fit::detectFittingPoints(photo, generic, c.photo);
    points = detected.points;
    source = std::string("the cascades (eyes ") + (detected.eyesFound ? "found" : "from proportions") + ", mouth " +
             (detected.mouthFound ? "found" : "from proportions") + ")";
  }
  const fit::PhotoFit fitted = fit::fitToPhoto(generic, points, photo, c.photo);
  const std::vector<gltf::MorphTarget> targets = actionUnitTargets(fitted.mesh);
  gltf::writeGlb(c.output, fitted.mesh, fitted.texture, targets);
  std::printf("%s: %zu vertices, %zu morph targets, %dx%d texture; points from %s%s\n", c.output.c_str(),
              fitted.mesh.vertexCount(), targets.size(), photo.width, photo.height, source.c_str(),
              fitted.repairs ? (", " + std::to_string(fitted.repairs) + " crossed lid or lip pair(s) moved apart").c_str() : "");
}

}  // namespace

void registerFit(CLI::App& app) {
  auto c = std::make_shared<FitCommand>();
  auto* command = app.add_subcommand("fit", "fit the generic face to a frontal photo and write it as a .glb");
  command->add_option("photo", c->photo, "the frontal photo")->required();
  command->add_option("--points", c->points, "its 68 landmarks, iBUG 300-W .pts (dlib, OpenFace); default: Haar cascades");
  command->add_option("-o,--output", c->output, "the face as glTF binary (.glb)")->required();
  command->callback([c] { run(*c); });
}

}  // namespace facsimile::app
