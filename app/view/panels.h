// The viewer's Dear ImGui panels, each a fixed window on its rectangle of the layout
// (app/view/layout.h): the captions over the video and the face, the controls
// column, the AU curves, and an invisible window over the face panel that turns
// drags into orbiting and the wheel into zooming. Called between
// ImGuiLayer::beginFrame and endFrame.
#pragma once

#include <string>
#include <vector>

#include "app/view/layout.h"
#include "app/view/viewer_state.h"

namespace facsimile::app::view {

// What the panels say about the input and the tracking.
struct PlaybackInfo {
  std::string input;     // one line: what is playing
  int frame = 0;         // frames shown so far (1-based number of the last)
  int frameCount = -1;   // all of them, -1 when unknown
  bool ended = false;    // no frame after this one
  bool live = false;     // a camera
  std::string tracking;  // the tracker's state
  double fps = 0.0;      // frames tracked per second, lately
};

void drawCaptions(const ViewLayout& layout, const ViewerState& state, const PlaybackInfo& info);
void drawControls(const Rect& at, ViewerState& state, const PlaybackInfo& info);
// One small plot per AU that has risen above zero, over the frames so far (the last
// kCurveFrames of a long input), on the 0-5 scale.
void drawCurves(const Rect& at, const std::vector<std::string>& names, const std::vector<std::vector<float>>& curves);
inline constexpr int kCurveFrames = 600;
// Orbit (drag) and zoom (wheel) over the face panel.
void handleFaceMouse(const Rect& face, ViewerState& state);
// Space play/pause, Right or . step, R restart, 1/2/3 wire/flat/textured, Esc or Q quit.
void handleKeys(ViewerState& state);

}  // namespace facsimile::app::view
