#include "flow/flow_color.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "core/error.h"
#include "flow/metrics.h"

namespace facsimile::flow {

namespace {

using Rgb = std::array<float, 3>;

// The Middlebury wheel: 55 hues in six ramps whose lengths follow how many shades the
// eye tells apart along each (more between red and yellow than yellow and green).
// Values are the reference's integer steps, floor(255 * i / length).
std::array<Rgb, 55> makeWheel() {
  struct Ramp {
    int length;
    int rising;   // channel that ramps 0 -> 255 (or -1)
    int falling;  // channel that ramps 255 -> 0 (or -1)
    int full;     // channel held at 255
  };
  // R->Y, Y->G, G->C, C->B, B->M, M->R.
  constexpr Ramp kRamps[] = {{15, 1, -1, 0}, {6, -1, 0, 1}, {4, 2, -1, 1},
                             {11, -1, 1, 2}, {13, 0, -1, 2}, {6, -1, 2, 0}};
  std::array<Rgb, 55> wheel{};
  int k = 0;
  for (const Ramp& ramp : kRamps) {
    for (int i = 0; i < ramp.length; ++i, ++k) {
      const float step = std::floor(255.0f * static_cast<float>(i) / static_cast<float>(ramp.length));
      wheel[k][ramp.full] = 255.0f;
      if (ramp.rising >= 0) wheel[k][ramp.rising] = step;
      if (ramp.falling >= 0) wheel[k][ramp.falling] = 255.0f - step;
    }
  }
  return wheel;
}

const std::array<Rgb, 55>& wheel() {
  static const std::array<Rgb, 55> kWheel = makeWheel();
  return kWheel;
}

// NaN carries no flow; neither does Middlebury's unknown marker (which covers infinities).
bool drawable(float u, float v) { return !std::isnan(u) && !std::isnan(v) && isKnownFlow(u, v); }

}  // namespace

ImageF flowToColor(const ImageF& flow, float maxMagnitude) {
  if (flow.channels != 2)
    throw InputError("flowToColor: flow must have 2 channels, got " + std::to_string(flow.channels));
  if (!(maxMagnitude >= 0.0f))
    throw InputError("flowToColor: maxMagnitude must be >= 0, got " + std::to_string(maxMagnitude));

  // Magnitudes in double, like the colour arithmetic below.
  double scale = maxMagnitude;
  if (scale == 0.0) {
    scale = 1e-6;
    for (size_t p = 0; p < flow.pixels(); ++p) {
      const float u = flow.data[2 * p], v = flow.data[2 * p + 1];
      if (drawable(u, v)) scale = std::max(scale, std::hypot(double{u}, double{v}));
    }
  }

  const auto& colours = wheel();
  const int hues = static_cast<int>(colours.size());
  ImageF image(flow.width, flow.height, 3, 0.0f);
  for (size_t p = 0; p < flow.pixels(); ++p) {
    const float u = flow.data[2 * p], v = flow.data[2 * p + 1];
    if (!drawable(u, v)) continue;  // stays black
    const double radius = std::hypot(double{u}, double{v}) / scale;
    // atan2(-v, -u) puts (1, 0) at -pi, the wheel's first entry (red), and (1, -eps)
    // near +pi, its last (red with a little blue). As in the reference, [-pi, pi] spans
    // entries 0..54, so the seam is one wheel step, not blended: our images match
    // published ones.
    const double angle = std::atan2(-double{v}, -double{u}) / std::numbers::pi;
    const double position = (angle + 1.0) / 2.0 * (hues - 1);
    const int k0 = std::clamp(static_cast<int>(std::floor(position)), 0, hues - 1);
    const int k1 = (k0 + 1) % hues;
    const double f = position - k0;
    for (int c = 0; c < 3; ++c) {
      double colour = ((1.0 - f) * colours[k0][c] + f * colours[k1][c]) / 255.0;
      // Inside the range, blend towards white by magnitude; outside it, keep the
      // hue but darken, so saturated-out pixels stay distinguishable.
      colour = radius <= 1.0 ? 1.0 - radius * (1.0 - colour) : colour * 0.75;
      image.data[3 * p + (2 - c)] = static_cast<float>(255.0 * colour);  // RGB -> BGR
    }
  }
  return image;
}

}  // namespace facsimile::flow
