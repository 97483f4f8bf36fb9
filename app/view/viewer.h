// The viewer (`facsimile view`): a GLFW window with Dear ImGui on Vulkan. The video
// plays with the tracker's view of it drawn over (the flow as colours or arrows, the
// six regions), the 3D face beside it moves with the tracked AUs or by hand (AU
// sliders, the six expression presets), and the AU curves grow underneath
// (app/view/layout.h has the arrangement). Frames are tracked as they are shown, by
// the loop `facsimile track` runs (track/frame_tracker.h).
#pragma once

#include <string>

#include "app/face_source.h"
#include "app/flow_options.h"
#include "flow/params.h"

namespace facsimile::app::view {

struct ViewerSettings {
  std::string input;     // a video, image folder or pattern; empty: the camera or the built-in sequence
  int camera = -1;       // a camera's number (-1: none)
  std::string sequence;  // the built-in synthetic sequence ("": surprise), without input or camera
  std::string regions;   // the first frame's regions.json (else found by the cascades)
  fit::FaceSource face;
  flow::FlowParams flow;
  Backend backend = Backend::Gpu;
  int neutralFrames = 10;
  std::string mode = "textured";   // wire, flat, textured
  std::string overlay = "colour";  // none, colour, arrows
  bool regionsOverlay = true;
  std::string expression;  // start with this preset, by hand, instead of following the tracking
  std::string size = "1280x720";
  bool paused = false;
  int frames = 0;  // 0: until closed; N: show N frames (playing: one video frame each), then exit
  std::string screenshot;
};

// Refuses bad settings with InputError before any window opens (the input and
// camera are opened first too); throws render::NoDisplayError without a display.
void runViewer(const ViewerSettings& settings);

}  // namespace facsimile::app::view
