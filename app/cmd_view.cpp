// facsimile view [INPUT] [--camera N] [--sequence S] [--regions F] [face, flow and
// backend options] [--mode M] [--overlay O] [--expression E] [--size WxH] [--paused]
// [--frames N --screenshot F.png]: the viewer (app/view/viewer.h). Without INPUT or
// a camera it plays the built-in synthetic sequence, so it needs nothing from outside.
// --frames shows that many frames (one video frame each while playing) and exits,
// saving the last with --screenshot as the window showed it: how it runs under
// xvfb-run in the tests. Without a display: one line, exit 1.
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "app/commands.h"
#include "app/face_source.h"
#include "app/flow_options.h"
#include "app/view/viewer.h"
#include "core/error.h"
#include "render/window.h"

namespace facsimile::app {

namespace {

struct ViewCommand {
  view::ViewerSettings settings;
  FlowOptions flow;
  bool noRegions = false;
};

void run(ViewCommand& c) {
  c.settings.flow = c.flow.params();
  c.settings.regionsOverlay = !c.noRegions;
  try {
    view::runViewer(c.settings);
  } catch (const render::NoDisplayError& e) {
    // Its own line rather than main()'s "facsimile: ...", as `show` words it.
    std::fprintf(stderr, "facsimile view: no display (%s); headless commands such as 'facsimile track' keep working\n",
                 e.what());
    std::fflush(stderr);
    std::exit(1);
  }
}

}  // namespace

void registerView(CLI::App& app) {
  auto c = std::make_shared<ViewCommand>();
  view::ViewerSettings& s = c->settings;
  auto* command = app.add_subcommand(
      "view",
      "the viewer: a video tracked as it plays, the 3D face beside it, AU sliders and curves (needs a display)");
  command->add_option("input", s.input, "video file, image folder or printf pattern (default: a built-in sequence)");
  command->add_option("--camera", s.camera, "a live camera by number instead of a file");
  command->add_option("--sequence", s.sequence, "the built-in synthetic sequence: surprise (default), smile or blink");
  command->add_option("--regions", s.regions, "regions.json of the first frame (default: found by the cascades)");
  command->add_option("--neutral-frames", s.neutralFrames, "frames at rest that AU thresholds are learnt from")
      ->capture_default_str();
  addFaceSourceOptions(*command, s.face);
  addFlowOptions(*command, c->flow);
  addBackendOption(*command, s.backend);
  command->add_option("--mode", s.mode, "the face: wire, flat or textured")->capture_default_str();
  command->add_option("--overlay", s.overlay, "the flow over the video: none, colour or arrows")->capture_default_str();
  command->add_flag("--no-regions", c->noRegions, "do not draw the tracked regions");
  command->add_option("--expression", s.expression, "start with this preset set by hand (happiness, sadness, ...)");
  command->add_option("--size", s.size, "window size WxH")->capture_default_str();
  command->add_flag("--paused", s.paused, "start paused on the first frame");
  command->add_option("--frames", s.frames, "show this many frames, then exit (0: until closed)");
  command->add_option("--screenshot", s.screenshot, "save the last frame as the window showed it (PNG)");
  command->callback([c, command] {
    // A camera number given, even a negative one, is a camera asked for (and refused).
    if (command->count("--camera") > 0 && c->settings.camera < 0)
      throw InputError("--camera " + std::to_string(c->settings.camera) + ": expected a camera number, 0 or more");
    run(*c);
  });
}

}  // namespace facsimile::app
