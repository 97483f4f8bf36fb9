#include "motion/anchor_match.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/image_sample.h"

namespace facsimile::motion {

double anchorMismatch(const ImageF& anchor, const ImageF& current, const ImageF& fromAnchor,
                      const std::vector<Point>& polygon) {
  const RegionPixels region = rasterize(polygon, anchor.width, anchor.height);
  std::vector<float> differences;
  differences.reserve(region.pixels.size());
  for (const Pixel& p : region.pixels) {
    const float u = fromAnchor.at(p.x, p.y, 0), v = fromAnchor.at(p.x, p.y, 1);
    if (!std::isfinite(u) || !std::isfinite(v)) continue;
    const float x = p.x + u, y = p.y + v;
    if (!(x >= 0.0f && y >= 0.0f && x < current.width - 1 && y < current.height - 1)) continue;
    differences.push_back(std::abs(anchor.at(p.x, p.y) - sampleBilinear(current, x, y)));
  }
  if (differences.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto middle = differences.begin() + differences.size() / 2;
  std::nth_element(differences.begin(), middle, differences.end());
  return *middle;
}

}  // namespace facsimile::motion
