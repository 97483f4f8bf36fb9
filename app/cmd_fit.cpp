// facsimile fit PHOTO [--points F.pts] -o face.glb: the generic face fitted to a
// frontal photo (paper §3.1; engine/fit/), written as a glTF binary with the photo as
// its texture and the Action Units as morph targets (engine/export/).
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <string>

#include "app/commands.h"
#include "app/face_source.h"
#include "core/error.h"
#include "export/gltf_export.h"
#include "face/action_units.h"
#include "io/atomic_file.h"

namespace facsimile::app {

namespace {

struct FitCommand {
  std::string photo, points, output;
};

bool endsWithGlb(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".glb";
}

void run(const FitCommand& c) {
  if (!endsWithGlb(c.output)) throw InputError("-o '" + c.output + "': the face is written as binary glTF; name it .glb");
  io::checkWritable(c.output);  // before the fit, not after it
  fit::FaceAssets fitted = fit::fitPhoto(c.photo, c.points);
  // One morph target per basis target (and per side where FACS has one-sided
  // action); the basis is built on the person's own shape, so a wider mouth opens
  // over its own width. Head movements (AU51-56) are rotations, not morphs.
  std::vector<gltf::MorphTarget> targets;
  for (face::AuTarget& t : fitted.basis.targets) targets.push_back({std::move(t.name), std::move(t.delta)});
  gltf::writeGlb(c.output, fitted.mesh, fitted.texture, targets);
  std::printf("%s: %zu vertices, %zu morph targets, %dx%d texture; %s\n", c.output.c_str(), fitted.mesh.vertexCount(),
              targets.size(), fitted.texture.width, fitted.texture.height, fitted.description.c_str());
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
