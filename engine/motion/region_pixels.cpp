#include "motion/region_pixels.h"

#include <algorithm>
#include <cmath>

namespace facsimile::motion {

RegionPixels rasterize(const std::vector<Point>& polygon, int width, int height) {
  RegionPixels region;
  rasterize(polygon, width, height, region);
  return region;
}

void rasterize(const std::vector<Point>& polygon, int width, int height, RegionPixels& region) {
  region.pixels.clear();
  region.centre = {};
  if (polygon.size() < 3 || width <= 0 || height <= 0) return;
  double top = polygon[0].y, bottom = polygon[0].y;
  for (const Point& p : polygon) {
    top = std::min(top, p.y);
    bottom = std::max(bottom, p.y);
  }
  const int y0 = std::max(0, static_cast<int>(std::ceil(top)));
  const int y1 = std::min(height - 1, static_cast<int>(std::floor(bottom)));
  thread_local std::vector<double> crossings;
  // Scanline fill at pixel centres: the edges crossing row y, sorted, pair up into
  // inside spans; edges are half-open in y so that a vertex is counted once.
  for (int y = y0; y <= y1; ++y) {
    crossings.clear();
    const double sy = y;
    for (size_t i = 0; i < polygon.size(); ++i) {
      const Point& a = polygon[i];
      const Point& b = polygon[(i + 1) % polygon.size()];
      if ((a.y <= sy) == (b.y <= sy)) continue;
      crossings.push_back(a.x + (sy - a.y) / (b.y - a.y) * (b.x - a.x));
    }
    std::sort(crossings.begin(), crossings.end());
    for (size_t i = 0; i + 1 < crossings.size(); i += 2) {
      const int xa = std::max(0, static_cast<int>(std::ceil(crossings[i])));
      const int xb = std::min(width - 1, static_cast<int>(std::floor(crossings[i + 1])));
      for (int x = xa; x <= xb; ++x) region.pixels.push_back({x, y});
    }
  }
  region.centre = centroid(region.pixels);
}

Bounds boundsOf(const std::vector<Point>& points) {
  if (points.empty()) return {};
  Bounds b{points[0].x, points[0].y, points[0].x, points[0].y};
  for (const Point& p : points) {
    b.minX = std::min(b.minX, p.x), b.maxX = std::max(b.maxX, p.x);
    b.minY = std::min(b.minY, p.y), b.maxY = std::max(b.maxY, p.y);
  }
  return b;
}

Point centroid(const std::vector<Pixel>& pixels) {
  if (pixels.empty()) return {};
  double sx = 0.0, sy = 0.0;
  for (const Pixel& p : pixels) {
    sx += p.x;
    sy += p.y;
  }
  return {sx / static_cast<double>(pixels.size()), sy / static_cast<double>(pixels.size())};
}

}  // namespace facsimile::motion
