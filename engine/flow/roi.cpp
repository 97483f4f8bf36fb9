#include "flow/roi.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"
#include "flow/pyramid.h"

namespace facsimile::flow {

namespace {

std::string describe(const Roi& r) {
  return std::to_string(r.width) + "x" + std::to_string(r.height) + " at (" + std::to_string(r.x) + ", " +
         std::to_string(r.y) + ")";
}

// One side of `size` px: [lo, hi) clamped, its start rounded down to a multiple of
// `align`, then grown to `minimum` — to the far side first, then back towards 0
// (keeping the start aligned) where the frame ends; the whole side if it is short.
void span(double lo, double hi, int size, int align, int minimum, int& start, int& length) {
  if (size <= minimum) {
    start = 0;
    length = size;
    return;
  }
  int a = std::clamp(static_cast<int>(std::floor(lo)), 0, size);
  int b = std::clamp(static_cast<int>(std::ceil(hi)), 0, size);
  a -= a % align;
  if (b - a < minimum) {
    b = std::min(size, a + minimum);
    if (b - a < minimum) a = (size - minimum) / align * align;
  }
  start = a;
  length = b - a;
}

int croppedLevels(const FlowParams& params) { return std::min(params.levels, kRoiLevels); }
// Origins at a multiple of this keep every cropped level's origin whole.
int alignment(const FlowParams& params) { return 1 << (croppedLevels(params) - 1); }

}  // namespace

Roi wholeFrame(int width, int height) { return {0, 0, width, height}; }

int minimumRoiSide(const FlowParams& p) {
  validate(p);
  const int atLevel = std::max(2 * p.radius + 1, 2 * (p.n + p.N) + 1);
  return atLevel << (croppedLevels(p) - 1);
}

Roi levelRoi(const Roi& roi, int width, int height, int level) {
  const auto whole = pyramidSizes(width, height, level + 1).back();
  if (level >= kRoiLevels) return {0, 0, whole.width, whole.height};
  const auto crop = pyramidSizes(roi.width, roi.height, level + 1).back();
  return {roi.x >> level, roi.y >> level, crop.width, crop.height};
}

Roi roiAround(const Box& box, int margin, int width, int height, const FlowParams& params) {
  if (!std::isfinite(box.minX) || !std::isfinite(box.minY) || !std::isfinite(box.maxX) || !std::isfinite(box.maxY))
    throw InputError("flow region of interest: the box is not finite");
  if (box.maxX < box.minX || box.maxY < box.minY || box.maxX < 0 || box.maxY < 0 || box.minX > width ||
      box.minY > height)
    throw InputError("flow region of interest: the box lies outside the " + std::to_string(width) + "x" +
                     std::to_string(height) + " frame or is inverted");
  if (margin < 0) throw InputError("flow region of interest: negative margin " + std::to_string(margin));
  const int align = alignment(params);
  const int minimum = minimumRoiSide(params);
  Roi roi;
  span(box.minX - margin, box.maxX + margin, width, align, minimum, roi.x, roi.width);
  span(box.minY - margin, box.maxY + margin, height, align, minimum, roi.y, roi.height);
  return roi;
}

void checkRoi(const Roi& roi, int width, int height, const FlowParams& params) {
  const int align = alignment(params);
  const int minimum = minimumRoiSide(params);
  if (roi.x < 0 || roi.y < 0 || roi.width < 1 || roi.height < 1 || roi.x + roi.width > width ||
      roi.y + roi.height > height)
    throw InputError("flow region of interest " + describe(roi) + " does not lie inside the " +
                     std::to_string(width) + "x" + std::to_string(height) + " frame");
  if (roi.x % align != 0 || roi.y % align != 0)
    throw InputError("flow region of interest " + describe(roi) + ": its origin must be a multiple of " +
                     std::to_string(align) + " (so that every cropped pyramid level starts on a whole pixel)");
  if (roi.width < minimum || roi.height < minimum)
    throw InputError("flow region of interest " + describe(roi) + " is too small: each side needs at least " +
                     std::to_string(minimum) + " px with these parameters");
}

void cropImage(const ImageF& image, const Roi& roi, ImageF& out) {
  if (out.width != roi.width || out.height != roi.height || out.channels != image.channels)
    out = ImageF(roi.width, roi.height, image.channels);
  const size_t row = static_cast<size_t>(roi.width) * image.channels;
  for (int y = 0; y < roi.height; ++y)
    std::copy_n(&image.data[(static_cast<size_t>(roi.y + y) * image.width + roi.x) * image.channels], row,
                &out.data[y * row]);
}

namespace {
void placeImage(const ImageF& cropped, const Roi& roi, int width, int height, ImageF& full) {
  const int c = cropped.channels;
  if (full.width != width || full.height != height || full.channels != c) full = ImageF(width, height, c);
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  for (int y = 0; y < height; ++y) {
    float* out = &full.data[static_cast<size_t>(y) * width * c];
    if (y < roi.y || y >= roi.y + roi.height) {
      std::fill_n(out, static_cast<size_t>(width) * c, kNaN);
      continue;
    }
    std::fill_n(out, static_cast<size_t>(roi.x) * c, kNaN);
    std::copy_n(&cropped.data[static_cast<size_t>(y - roi.y) * roi.width * c], static_cast<size_t>(roi.width) * c,
                out + static_cast<size_t>(roi.x) * c);
    std::fill_n(out + static_cast<size_t>(roi.x + roi.width) * c, static_cast<size_t>(width - roi.x - roi.width) * c,
                kNaN);
  }
}
}  // namespace

void placeField(const FlowField& cropped, const Roi& roi, int width, int height, FlowField& full) {
  placeImage(cropped.flow, roi, width, height, full.flow);
  if (cropped.covariance.empty())
    full.covariance = ImageF();
  else
    placeImage(cropped.covariance, roi, width, height, full.covariance);
}

}  // namespace facsimile::flow
