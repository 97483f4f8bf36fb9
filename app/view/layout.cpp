#include "app/view/layout.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace facsimile::app::view {

namespace {

constexpr int kMargin = 8;
constexpr int kCaption = 22;        // one line of ImGui's default font with padding
constexpr double kTopShare = 0.62;  // of the height, for the video and the face

// The largest rectangle of the video's aspect inside `box`, centred in it.
Rect fit(const Rect& box, int videoWidth, int videoHeight) {
  const double scale =
      std::min(static_cast<double>(box.width) / videoWidth, static_cast<double>(box.height) / videoHeight);
  Rect r;
  r.width = std::max(1, static_cast<int>(std::floor(videoWidth * scale)));
  r.height = std::max(1, static_cast<int>(std::floor(videoHeight * scale)));
  r.x = box.x + (box.width - r.width) / 2;
  r.y = box.y + (box.height - r.height) / 2;
  return r;
}

}  // namespace

void checkWindowSize(int width, int height, const char* option) {
  if (width < kMinWindowWidth || height < kMinWindowHeight)
    throw InputError(std::string(option) + " " + std::to_string(width) + "x" + std::to_string(height) +
                     ": the viewer needs at least " + std::to_string(kMinWindowWidth) + "x" +
                     std::to_string(kMinWindowHeight));
}

ViewLayout layoutView(int width, int height, int videoWidth, int videoHeight) {
  checkWindowSize(width, height, "window");
  if (videoWidth < 1 || videoHeight < 1) throw InputError("the video has no pixels");
  ViewLayout l;
  const int controlsWidth = std::clamp(width / 4, 260, 360);
  l.controls = {width - controlsWidth, 0, controlsWidth, height};
  const int left = width - controlsWidth - 2 * kMargin;  // the area left of the controls
  const int panelWidth = (left - kMargin) / 2;
  const int top = kMargin + kCaption;
  const int panelHeight = static_cast<int>(std::lround((height - 2 * kMargin) * kTopShare)) - kCaption;
  l.videoCaption = {kMargin, kMargin, panelWidth, kCaption};
  l.videoBox = {kMargin, top, panelWidth, panelHeight};
  l.video = fit(l.videoBox, videoWidth, videoHeight);
  l.faceCaption = {2 * kMargin + panelWidth, kMargin, panelWidth, kCaption};
  l.face = {2 * kMargin + panelWidth, top, panelWidth, panelHeight};
  const int curvesTop = top + panelHeight + kMargin;
  l.curves = {kMargin, curvesTop, left, height - curvesTop - kMargin};
  return l;
}

}  // namespace facsimile::app::view
