// facsimile show [--face F | --photo P [--points F]] [--mode M] [--size WxH] [--expression E]
// [--frames N --screenshot F.png]: a face (app/face_source.h; the generic one by
// default) in a window (engine/render: Window, Presenter over the offscreen Renderer).
// Keys: 1/2/3 wire/flat/textured, E next expression, N neutral, arrows or a drag with
// the left button orbit, scroll or +/- zoom, Esc or Q quit. --frames renders that many
// frames and exits (with --screenshot, saving the last one as the window showed it),
// which is how it runs under xvfb-run in the tests.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/face_source.h"
#include "app/flow_options.h"
#include "core/error.h"
#include "face/action_units.h"
#include "face/expressions.h"
#include "io/color_image.h"
#include "io/image_io.h"
#include "render/presenter.h"
#include "render/renderer.h"
#include "render/window.h"

namespace facsimile::app {

namespace {

struct ShowCommand {
  fit::FaceSource source;
  std::string mode = "textured";
  std::string size = "800x800";
  int frames = 0;  // 0: until closed
  std::string screenshot;
  std::string expression;  // start with this preset instead of the neutral face
};

constexpr float kOrbitStep = 5.0f;    // degrees per arrow press
constexpr float kDragDegrees = 0.4f;  // degrees per pixel dragged
constexpr float kZoomStep = 1.1f;     // per +/- press or scroll notch

// What the keys and the mouse change.
struct ViewerState {
  render::View view;
  int expression = -1;  // into face::expressionNames(); -1: neutral
  bool quit = false;
  bool changed = true;
};

void apply(const render::InputEvent& event, ViewerState& state) {
  using render::Key;
  render::Camera& camera = state.view.camera;
  switch (event.kind) {
    case render::InputEvent::Kind::Drag:
      camera.orbit(static_cast<float>(-event.dx) * kDragDegrees, static_cast<float>(event.dy) * kDragDegrees);
      break;
    case render::InputEvent::Kind::Scroll:
      camera.zoom(std::pow(kZoomStep, static_cast<float>(event.dy)));
      break;
    case render::InputEvent::Kind::Key:
      switch (event.key) {
        case Key::One:
          state.view.mode = render::RenderMode::Wire;
          break;
        case Key::Two:
          state.view.mode = render::RenderMode::Flat;
          break;
        case Key::Three:
          state.view.mode = render::RenderMode::Textured;
          break;
        case Key::Left:
          camera.orbit(-kOrbitStep, 0.0f);
          break;
        case Key::Right:
          camera.orbit(kOrbitStep, 0.0f);
          break;
        case Key::Up:
          camera.orbit(0.0f, kOrbitStep);
          break;
        case Key::Down:
          camera.orbit(0.0f, -kOrbitStep);
          break;
        case Key::Plus:
          camera.zoom(kZoomStep);
          break;
        case Key::Minus:
          camera.zoom(1.0f / kZoomStep);
          break;
        case Key::E:
          state.expression = (state.expression + 1) % static_cast<int>(face::expressionNames().size());
          break;
        case Key::N:
          state.expression = -1;
          break;
        case Key::Escape:
        case Key::Q:
          state.quit = true;
          break;
        default:
          break;
      }
      break;
  }
  state.changed = true;
}

void run(const ShowCommand& c) {
  int width = 0, height = 0;
  parseSize(c.size, "--size", width, height);
  if (c.frames < 0) throw InputError("--frames " + std::to_string(c.frames) + ": expected 1 or more");
  if (!c.screenshot.empty()) io::checkImageWritable(c.screenshot);
  const int frames = !c.screenshot.empty() && c.frames == 0 ? 1 : c.frames;
  ViewerState state;
  state.view.mode = render::parseRenderMode(c.mode);
  if (!c.expression.empty()) {
    (void)face::expression(c.expression);  // InputError naming the presets
    const auto& names = face::expressionNames();
    state.expression = static_cast<int>(std::find(names.begin(), names.end(), c.expression) - names.begin());
  }

  std::unique_ptr<render::WindowSystem> system;
  try {
    system = std::make_unique<render::WindowSystem>();
  } catch (const render::NoDisplayError& e) {
    // Its own line rather than main()'s "facsimile: ...", as the issue words it.
    std::fprintf(stderr, "facsimile show: no display (%s); headless commands such as 'facsimile render' keep working\n",
                 e.what());
    std::fflush(stderr);
    std::exit(1);
  }
  gpu::ContextOptions options;
  options.device = deviceOption();
  const gpu::Context context(system->contextOptions(options));

  const fit::FaceAssets face = fit::loadFace(c.source);
  const face::FaceMesh& mesh = face.mesh;
  const face::AuBasis& basis = face.basis;
  std::vector<glm::vec3> positions = mesh.positions;
  int shownExpression = -1;
  render::Renderer renderer(context);
  renderer.setMesh(mesh);
  renderer.setTexture(face.texture);
  state.view.camera = render::Camera::framing(mesh.positions, static_cast<float>(width) / height);

  render::Window window(*system, context, width, height, "facsimile show");
  render::Presenter presenter(context, window);
  if (frames == 0)
    std::printf(
        "facsimile show: 1/2/3 wire/flat/textured, E next expression, N neutral, arrows or drag orbit, scroll or +/- "
        "zoom, Esc or Q quit\n");

  ImageRGBA shot;
  int shown = 0;
  while (!window.shouldClose() && !state.quit) {
    if (frames == 0 && !state.changed)
      window.waitEvents();
    else
      window.pollEvents();
    for (const render::InputEvent& event : window.takeInput()) apply(event, state);
    if (state.quit) break;
    if (state.expression != shownExpression) {
      // The face is deformed on the CPU (well under a millisecond) and drawn as given.
      if (state.expression < 0)
        positions = mesh.positions;
      else
        face::deform(mesh, basis, face::expression(face::expressionNames()[state.expression]), positions);
      shownExpression = state.expression;
      if (frames == 0 && state.expression >= 0)
        std::printf("expression: %s\n", face::expressionNames()[state.expression].c_str());
    }
    const bool last = frames > 0 && shown + 1 == frames;
    const bool presented =
        presenter.present(renderer, positions, state.view, last && !c.screenshot.empty() ? &shot : nullptr);
    if (!presented) {  // minimised, or resized meanwhile: wait a little for the window system
      window.waitEventsFor(0.05);
      continue;
    }
    state.changed = false;
    if (++shown == frames) break;
  }
  presenter.waitIdle();
  if (!c.screenshot.empty()) {
    if (shot.empty()) throw Error("facsimile show: the window closed before frame " + std::to_string(frames));
    io::saveColor(c.screenshot, shot);
  }
}

}  // namespace

void registerShow(CLI::App& app) {
  auto c = std::make_shared<ShowCommand>();
  auto* command = app.add_subcommand("show", "open a window with a face (needs a display)");
  addFaceSourceOptions(*command, c->source);
  command->add_option("--mode", c->mode, "wire, flat or textured")->capture_default_str();
  command->add_option("--size", c->size, "window size WxH")->capture_default_str();
  command->add_option("--expression", c->expression, "start with this expression (happiness, sadness, ...)");
  command->add_option("--frames", c->frames, "render this many frames, then exit (0: until closed)");
  command->add_option("--screenshot", c->screenshot, "save the last frame as the window showed it (PNG)");
  command->callback([c] { run(*c); });
}

}  // namespace facsimile::app
