// ImageRGBA — an 8-bit colour image, R, G, B, A interleaved, row-major, no padding:
// the layout of a Vulkan R8G8B8A8 image, so textures upload and rendered frames read
// back as plain copies. (Flow quantities stay ImageF; this is for pictures.)
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace facsimile {

struct ImageRGBA {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> data;  // width * height * 4

  ImageRGBA() = default;
  ImageRGBA(int w, int h, uint8_t r = 0, uint8_t g = 0, uint8_t b = 0, uint8_t a = 255)
      : width(w), height(h), data(static_cast<size_t>(w) * h * 4) {
    for (size_t i = 0; i < data.size(); i += 4) data[i] = r, data[i + 1] = g, data[i + 2] = b, data[i + 3] = a;
  }

  [[nodiscard]] bool empty() const { return data.empty(); }
  [[nodiscard]] size_t pixels() const { return static_cast<size_t>(width) * height; }
  uint8_t* at(int x, int y) { return &data[(static_cast<size_t>(y) * width + x) * 4]; }
  [[nodiscard]] const uint8_t* at(int x, int y) const { return &data[(static_cast<size_t>(y) * width + x) * 4]; }
};

}  // namespace facsimile
