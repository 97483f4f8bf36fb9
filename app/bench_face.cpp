#include "app/bench_face.h"

#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "app/flow_options.h"
#include "app/timing.h"
#include "core/error.h"
#include "face/action_units.h"
#include "face/expressions.h"
#include "face/generic_face.h"
#include "face/skin_texture.h"
#include "render/renderer.h"

namespace facsimile::app {

namespace {

struct FaceBench {
  std::string size = "512x512";
  int repeat = 50;
};

void run(const FaceBench& c) {
  int width = 0, height = 0;
  parseSize(c.size, "--size", width, height);
  if (c.repeat < 1) throw InputError("--repeat " + std::to_string(c.repeat) + ": expected 1 or more");
  const face::FaceMesh& mesh = face::genericFace();
  const face::AuBasis& basis = face::genericAuBasis();

  // deform(): a preset, a preset with a head turn, and every target at once; each
  // timing the median over `repeat` batches of 1000 calls.
  face::AuIntensities all;
  for (const face::AuTarget& t : basis.targets) all[t.name] = 0.3f;
  all["AU51"] = 0.5f;
  face::AuIntensities fear = face::expression("fear");
  fear["AU51"] = 0.4f;
  const std::pair<std::string, face::AuIntensities> cases[] = {
      {"happiness (2 AUs)", face::expression("happiness")},
      {"fear (7 AUs) + head turn", fear},
      {"all " + std::to_string(basis.targets.size()) + " targets + head turn", all}};
  std::vector<glm::vec3> positions(mesh.vertexCount());
  constexpr int kBatch = 1000;
  std::printf("deform, %zu vertices (target <= 0.1 ms)        ms\n", mesh.vertexCount());
  for (const auto& [label, intensities] : cases) {
    const auto& aus = intensities;  // a structured binding clang 14 cannot capture
    face::deform(mesh, basis, aus, positions);
    const double ms = medianMs(c.repeat, [&] {
      for (int k = 0; k < kBatch; ++k) face::deform(mesh, basis, aus, positions);
    });
    std::printf("  %-40s %8.4f\n", label.c_str(), ms / kBatch);
  }

  // A frame drawn and read back, the resources reused as a video loop reuses them.
  const std::unique_ptr<gpu::Context> context = makeContext();
  render::Renderer renderer(*context);
  renderer.setMesh(mesh);
  renderer.setTexture(face::generateSkinTexture(mesh));
  face::deform(mesh, basis, face::expression("happiness"), positions);
  render::View view;
  view.width = width;
  view.height = height;
  view.camera = render::Camera::framing(mesh.positions, static_cast<float>(width) / static_cast<float>(height));
  ImageRGBA frame;
  std::printf("render + readback, %dx%d, %s (target <= 5 ms at 512x512 textured)   ms\n", width, height,
              context->info().name.c_str());
  for (render::RenderMode mode : {render::RenderMode::Wire, render::RenderMode::Flat, render::RenderMode::Textured}) {
    view.mode = mode;
    renderer.render(positions, view, frame);  // first use: pipelines, the target
    const double ms = medianMs(c.repeat, [&] { renderer.render(positions, view, frame); });
    std::printf("  %-40s %8.3f\n", std::string(render::renderModeName(mode)).c_str(), ms);
  }
}

}  // namespace

void addFaceBench(CLI::App& bench) {
  auto c = std::make_shared<FaceBench>();
  auto* command = bench.add_subcommand("face", "ms to deform the generic face and to render and read back a frame");
  command->add_option("--size", c->size, "rendered frame size WxH")->capture_default_str();
  command->add_option("--repeat", c->repeat, "runs per measurement (median)")->capture_default_str();
  command->callback([c] { run(*c); });
}

}  // namespace facsimile::app
