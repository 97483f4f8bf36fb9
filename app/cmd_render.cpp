// facsimile render: one picture of a face — the generic one, a fitted .glb or a photo
// fitted on the spot — with Action Units or an expression, in any of the renderer's
// modes and from any angle, headless (engine/render's offscreen pass).
#include <cmath>
#include <cstdio>
#include <utility>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/face_source.h"
#include "app/flow_options.h"
#include "core/error.h"
#include "face/action_units.h"
#include "face/expressions.h"
#include "io/atomic_file.h"
#include "io/color_image.h"
#include "io/image_io.h"
#include "render/renderer.h"
#include "render/render_target.h"

namespace facsimile::app {

namespace {

struct RenderCommand {
  fit::FaceSource source;
  std::string aus, expression, scale = "unit", mode = "textured", size = "512x512", output;
  float yaw = 0.0f, pitch = 0.0f;
};

void run(const RenderCommand& c) {
  // Everything a user can get wrong is checked before the face is loaded or fitted.
  int width = 0, height = 0;
  parseSize(c.size, "--size", width, height);
  io::checkImageWritable(c.output);
  io::checkWritable(c.output);
  const render::RenderMode mode = render::parseRenderMode(c.mode);
  for (const auto& [name, degrees] : {std::pair{"--yaw", c.yaw}, std::pair{"--pitch", c.pitch}})
    if (!std::isfinite(degrees)) throw InputError(std::string(name) + " " + std::to_string(degrees) + ": expected degrees");
  if (c.scale != "unit" && c.scale != "openface")
    throw InputError("--scale '" + c.scale + "': expected unit (0-1) or openface (0-5)");
  face::AuIntensities intensities;
  if (!c.expression.empty()) intensities = face::expression(c.expression);
  // --aus after --expression: its values replace the preset's for the AUs it names.
  for (const auto& [name, value] :
       face::parseAuList(c.aus, c.scale == "openface" ? face::AuScale::OpenFace : face::AuScale::Unit))
    intensities[name] = value;

  const std::unique_ptr<gpu::Context> context = makeContext();
  render::checkRenderSize(*context, width, height);
  const fit::FaceAssets face = fit::loadFace(c.source);
  const std::vector<glm::vec3> positions = face::deform(face.mesh, face.basis, intensities);

  render::Renderer renderer(*context);
  renderer.setMesh(face.mesh);
  renderer.setTexture(face.texture);
  render::View view;
  view.mode = mode;
  view.width = width;
  view.height = height;
  // Framed on the neutral face, so that an expression or a head turn moves within
  // the picture instead of re-framing it.
  view.camera = render::Camera::framing(face.mesh.positions, static_cast<float>(width) / static_cast<float>(height));
  view.camera.orbit(c.yaw, c.pitch);
  io::saveColor(c.output, renderer.render(positions, view));
  std::printf("%s: %dx%d %s, %s, %zu AU(s) set\n", c.output.c_str(), width, height,
              std::string(render::renderModeName(mode)).c_str(), face.description.c_str(), intensities.size());
}

}  // namespace

void registerRender(CLI::App& app) {
  auto c = std::make_shared<RenderCommand>();
  auto* command = app.add_subcommand("render", "render a face with Action Units or an expression to an image");
  addFaceSourceOptions(*command, c->source);
  command->add_option("--aus", c->aus, "Action Units and intensities, e.g. \"AU12=0.8,AU06=0.5\" (see 'facsimile face aus')");
  command->add_option("--expression", c->expression, "happiness, sadness, surprise, fear, anger or disgust");
  command->add_option("--scale", c->scale, "intensities of --aus on 0-1 (unit) or OpenFace's 0-5 (openface)")
      ->capture_default_str();
  command->add_option("--mode", c->mode, "wire, flat or textured")->capture_default_str();
  command->add_option("--size", c->size, "image size WxH")->capture_default_str();
  command->add_option("--yaw", c->yaw, "camera orbit, degrees (+ towards the subject's left)")->capture_default_str();
  command->add_option("--pitch", c->pitch, "camera orbit, degrees (+ from above)")->capture_default_str();
  command->add_option("-o,--output", c->output, "the picture (PNG, or any format OpenCV writes)")->required();
  command->callback([c] { run(*c); });
}

}  // namespace facsimile::app
