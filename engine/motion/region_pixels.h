// The pixels a region covers: a polygon (a quadrilateral for the face and eyes, a
// mask outline for the brows and mouth) rasterised onto the image grid, and its
// centre — the origin of the region's model coordinates (DESIGN §2).
#pragma once

#include <vector>

namespace facsimile::motion {

struct Point {
  double x = 0.0, y = 0.0;
};

struct Pixel {
  int x = 0, y = 0;
};

struct RegionPixels {
  std::vector<Pixel> pixels;
  Point centre;  // the pixels' centroid
};

// Pixels whose centres lie inside the polygon (even-odd rule), clipped to the image.
// Not cv::fillPoly: it also fills every pixel its outline touches, about one pixel
// more on each side, and a region re-rasterised each frame would grow by that.
RegionPixels rasterize(const std::vector<Point>& polygon, int width, int height);
// The same into `out`, reusing its storage.
void rasterize(const std::vector<Point>& polygon, int width, int height, RegionPixels& out);

Point centroid(const std::vector<Pixel>& pixels);

// A point list's extent (all zeros for an empty one).
struct Bounds {
  double minX = 0.0, minY = 0.0, maxX = 0.0, maxY = 0.0;
  [[nodiscard]] double width() const { return maxX - minX; }
  [[nodiscard]] double height() const { return maxY - minY; }
};
Bounds boundsOf(const std::vector<Point>& points);

}  // namespace facsimile::motion
