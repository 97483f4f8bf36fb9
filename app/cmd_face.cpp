// facsimile face generate -o DIR: rebuilds the generic face's asset files
// (generic_face.obj + generic_face.json, paper §3.1) from the generator, so that
// assets/face/ can always be remade from the code; both written atomically.
// facsimile face aus: every Action Unit name the face accepts, with what it does.
// facsimile face bench: the time of one deform() (target ≤ 0.1 ms).
// facsimile face figures -o DIR: the README's pictures of the face (app/face_figures.h).
#include <chrono>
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

namespace facsimile::app {

namespace {

void generate(const std::string& folder) {
  if (!std::filesystem::is_directory(folder)) throw InputError("'" + folder + "': not a folder");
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

// Mean wall time of deform() over many calls, for a preset and for every target at once.
void bench() {
  const face::FaceMesh& mesh = face::genericFace();
  const face::AuBasis& basis = face::genericAuBasis();
  std::vector<glm::vec3> out(mesh.vertexCount());
  face::AuIntensities all;
  for (const face::AuTarget& t : basis.targets) all[t.name] = 0.3f;
  all["AU51"] = 0.5f;
  const std::pair<const char*, face::AuIntensities> cases[] = {
      {"happiness (2 AUs)", face::expression("happiness")},
      {"fear (7 AUs) + head turn", [] { auto a = face::expression("fear"); a["AU51"] = 0.4f; return a; }()},
      {"all targets + head", all}};
  constexpr int kRuns = 2000;
  for (const auto& [label, aus] : cases) {
    face::deform(mesh, basis, aus, out);  // warm
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < kRuns; ++i) face::deform(mesh, basis, aus, out);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / kRuns;
    std::printf("deform %zu vertices, %-26s %.4f ms\n", mesh.vertexCount(), label, ms);
  }
}

}  // namespace

void registerFace(CLI::App& app) {
  auto* command = app.add_subcommand("face", "the generic 3D face: rebuild its asset, list its Action Units, time deform");
  command->require_subcommand(1);
  auto* gen = command->add_subcommand("generate", "write generic_face.obj and generic_face.json into a folder");
  static std::string folder;
  gen->add_option("-o,--output", folder, "folder to write into (e.g. assets/face)")->required();
  gen->callback([] { generate(folder); });
  command->add_subcommand("aus", "list the Action Units, their one-sided variants and the expressions")
      ->callback(listAus);
  auto* figures = command->add_subcommand("figures", "render the labelled fitting points and the expression sheet");
  static std::string figuresFolder;
  figures->add_option("-o,--output", figuresFolder, "folder to write into (e.g. docs)")->required();
  figures->callback([] { writeFaceFigures(figuresFolder); });
  command->add_subcommand("bench", "time deform() of the generic face (target <= 0.1 ms)")->callback(bench);
}

}  // namespace facsimile::app
