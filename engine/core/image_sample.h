// Bilinear sampling of an ImageF between pixel centres, with replicated borders:
// the CPU flow's warp, upsampling and chaining (flow/cpu.cpp, mirrored by the
// shaders' flow_sample.glsl to the last rounding) and the tracker's photometric
// check (motion/anchor_match.cpp) read images the same way.
#pragma once

#include <algorithm>
#include <cmath>

#include "core/image.h"

namespace facsimile {

// Channel `c` of `image` at (x, y), clamped into the image first; a NaN coordinate
// reads as 0 (the comparisons below are false for it, where std::clamp would pass it
// on to the index).
inline float sampleBilinear(const ImageF& image, float x, float y, int c = 0) {
  const float lastX = static_cast<float>(image.width - 1), lastY = static_cast<float>(image.height - 1);
  x = x > 0.0f ? (x < lastX ? x : lastX) : 0.0f;
  y = y > 0.0f ? (y < lastY ? y : lastY) : 0.0f;
  const int x0 = static_cast<int>(std::floor(x));
  const int y0 = static_cast<int>(std::floor(y));
  const int x1 = std::min(x0 + 1, image.width - 1);
  const int y1 = std::min(y0 + 1, image.height - 1);
  const float fx = x - static_cast<float>(x0);
  const float fy = y - static_cast<float>(y0);
  const float top = (1.0f - fx) * image.at(x0, y0, c) + fx * image.at(x1, y0, c);
  const float bottom = (1.0f - fx) * image.at(x0, y1, c) + fx * image.at(x1, y1, c);
  return (1.0f - fy) * top + fy * bottom;
}

}  // namespace facsimile
