// ImageF — a float image with interleaved channels, row-major, no padding.
//
// This is the CPU-side layout of every flow quantity (band-passed images, flow
// (u,v), covariances (sxx,sxy,syy)), and exactly the layout of the storage buffers
// the compute shaders read and write, so uploads and parity checks are plain copies.
#pragma once

#include <cstddef>
#include <vector>

namespace facsimile {

struct ImageF {
  int width = 0;
  int height = 0;
  int channels = 1;
  std::vector<float> data;

  ImageF() = default;
  ImageF(int w, int h, int c = 1, float fill = 0.0f)
      : width(w), height(h), channels(c), data(static_cast<size_t>(w) * h * c, fill) {}

  [[nodiscard]] bool empty() const { return data.empty(); }
  [[nodiscard]] size_t pixels() const { return static_cast<size_t>(width) * height; }
  [[nodiscard]] size_t bytes() const { return data.size() * sizeof(float); }
  [[nodiscard]] bool sameShape(const ImageF& o) const {
    return width == o.width && height == o.height && channels == o.channels;
  }

  float& at(int x, int y, int c = 0) {
    return data[(static_cast<size_t>(y) * width + x) * channels + c];
  }
  [[nodiscard]] float at(int x, int y, int c = 0) const {
    return data[(static_cast<size_t>(y) * width + x) * channels + c];
  }
};

}  // namespace facsimile
