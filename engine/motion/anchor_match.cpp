#include "motion/anchor_match.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/image_sample.h"

namespace facsimile::motion {

void appendAnchorDifferences(const ImageF& anchor, const ImageF& current, const ImageF& fromAnchor,
                             std::span<const Pixel> pixels, std::vector<float>& out) {
  for (const Pixel& p : pixels) {
    const float u = fromAnchor.at(p.x, p.y, 0), v = fromAnchor.at(p.x, p.y, 1);
    if (!std::isfinite(u) || !std::isfinite(v)) continue;
    const float x = p.x + u, y = p.y + v;
    if (!(x >= 0.0f && y >= 0.0f && x < current.width - 1 && y < current.height - 1)) continue;
    out.push_back(std::abs(anchor.at(p.x, p.y) - sampleBilinear(current, x, y)));
  }
}

double medianDifference(std::vector<float>& differences) {
  if (differences.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto middle = differences.begin() + differences.size() / 2;
  std::nth_element(differences.begin(), middle, differences.end());
  return *middle;
}

double anchorMismatch(const ImageF& anchor, const ImageF& current, const ImageF& fromAnchor,
                      const std::vector<Point>& polygon) {
  // Scratch kept between calls: a face's pixels and differences are half a megabyte,
  // and fresh memory each frame costs a VM more in page faults than the check itself.
  thread_local RegionPixels region;
  thread_local std::vector<float> differences;
  rasterize(polygon, anchor.width, anchor.height, region);
  differences.clear();
  appendAnchorDifferences(anchor, current, fromAnchor, region.pixels, differences);
  return medianDifference(differences);
}

}  // namespace facsimile::motion
