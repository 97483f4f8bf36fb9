// facsimile face generate -o DIR: rebuilds the generic face's asset files
// (generic_face.obj + generic_face.json, paper §3.1) from the generator, so that
// assets/face/ can always be remade from the code; both written atomically.
// facsimile face aus: every Action Unit name the face accepts, with what it does.
// (deform()'s time is measured by `facsimile bench face`.)
// facsimile face figures -o DIR: the README's pictures of the face (app/face_figures.h).
#include <cstdio>
#include <filesystem>
#include <string>

#include "app/commands.h"
#include "app/face_figures.h"
#include "core/error.h"
#include "face/action_units.h"
#include "face/au_catalog.h"
#include "face/expressions.h"
#include "face/face_asset.h"
#include "face/generic_face.h"
#include "io/atomic_file.h"
#include "io/folder_lock.h"

namespace facsimile::app {

namespace {

void generate(const std::string& folder) {
  const io::FolderLock lock(folder);  // made if missing, as every command's output folder
  const face::FaceMesh mesh = face::buildGenericFace();
  const std::string obj = face::faceObjText(mesh);
  const std::string json = face::faceSidecarText(mesh, face::kGenericFaceVersion);
  const std::filesystem::path dir(folder);
  io::writeFileAtomically((dir / "generic_face.obj").string(), {obj.data(), obj.size()});
  io::writeFileAtomically((dir / "generic_face.json").string(), {json.data(), json.size()});
  std::printf("generic face v%d: %zu vertices, %zu triangles -> %s\n", face::kGenericFaceVersion, mesh.vertexCount(),
              mesh.triangleCount(), folder.c_str());
}

void listAus() {
  for (const face::AuDefinition& au : face::auDefinitions()) {
    const char* sides = au.laterality == face::Laterality::Bilateral      ? ""
                        : au.laterality == face::Laterality::AlsoOneSided ? "  (also _L, _R)"
                                                                          : "  (only _L, _R)";
    std::printf("%.*s  %.*s%s\n", int(au.code.size()), au.code.data(), int(au.name.size()), au.name.data(), sides);
  }
  std::printf("AU51/AU52  head turn left/right, AU53/AU54 head up/down, AU55/AU56 tilt left/right (%.0f° at 1)\n",
              face::kHeadAngleDegrees);
  std::printf("expressions:");
  for (const std::string& e : face::expressionNames()) std::printf(" %s", e.c_str());
  std::printf("\n");
}

}  // namespace

void registerFace(CLI::App& app) {
  auto* command = app.add_subcommand("face", "the generic 3D face: rebuild its asset, list its Action Units, draw its figures");
  command->require_subcommand(1);
  auto* gen = command->add_subcommand("generate", "write generic_face.obj and generic_face.json into a folder");
  static std::string folder;
  gen->add_option("-o,--output", folder, "folder to write into, created if missing (e.g. assets/face)")->required();
  gen->callback([] { generate(folder); });
  command->add_subcommand("aus", "list the Action Units, their one-sided variants and the expressions")
      ->callback(listAus);
  auto* figures = command->add_subcommand("figures", "render the labelled fitting points and the expression sheet");
  static std::string figuresFolder;
  figures->add_option("-o,--output", figuresFolder, "folder to write into, created if missing (e.g. docs)")->required();
  figures->callback([] { writeFaceFigures(figuresFolder); });
}

}  // namespace facsimile::app
