#include "motion/face_regions.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "core/error.h"

namespace facsimile::motion {

std::string_view regionName(RegionId id) {
  switch (id) {
    case RegionId::Face: return "face";
    case RegionId::EyeLeft: return "eye_left";
    case RegionId::EyeRight: return "eye_right";
    case RegionId::BrowLeft: return "brow_left";
    case RegionId::BrowRight: return "brow_right";
    case RegionId::Mouth: return "mouth";
  }
  return "?";
}

bool parseRegionName(std::string_view name, RegionId& id) {
  for (RegionId r : kRegions) {
    if (regionName(r) == name) {
      id = r;
      return true;
    }
  }
  return false;
}

ModelKind modelFor(RegionId id) {
  switch (id) {
    case RegionId::Face: return ModelKind::Planar;
    case RegionId::EyeLeft:
    case RegionId::EyeRight: return ModelKind::Affine;
    default: return ModelKind::AffineCurvature;
  }
}

double quadHeight(const std::vector<Point>& q) {
  return 0.5 * (std::hypot(q[0].x - q[3].x, q[0].y - q[3].y) + std::hypot(q[1].x - q[2].x, q[1].y - q[2].y));
}

bool isQuad(RegionId id) { return id == RegionId::Face || id == RegionId::EyeLeft || id == RegionId::EyeRight; }

void validateRegions(const FaceRegions& regions, int width, int height, std::string_view source) {
  const std::string where = std::string(source) + ": region '";
  for (RegionId id : kRegions) {
    const auto& outline = regions[id];
    const std::string name = where + std::string(regionName(id)) + "'";
    if (isQuad(id) && outline.size() != 4)
      throw InputError(name + " needs 4 corners, has " + std::to_string(outline.size()));
    if (outline.size() < 3) throw InputError(name + " needs an outline of 3 or more points, has " + std::to_string(outline.size()));
    for (size_t i = 0; i < outline.size(); ++i) {
      const Point& p = outline[i];
      char at[96];
      std::snprintf(at, sizeof at, "point %zu at (%.1f, %.1f)", i, p.x, p.y);
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) throw InputError(name + ": " + at + " is not a finite number");
      if (p.x < 0.0 || p.y < 0.0 || p.x > width - 1.0 || p.y > height - 1.0)
        throw InputError(name + " lies outside the " + std::to_string(width) + "x" + std::to_string(height) +
                         " image: " + at);
    }
    if (isQuad(id)) {
      // Corners top-left, top-right, bottom-right, bottom-left: clockwise on the
      // screen (y down) without crossing, and the first edge on top — the heights
      // of face and eyes are read from the edges 0-3 and 1-2.
      bool clockwise = true;
      for (int i = 0; i < 4; ++i) {
        const Point& a = outline[i];
        const Point& b = outline[(i + 1) % 4];
        const Point& c = outline[(i + 2) % 4];
        if ((b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x) <= 0.0) clockwise = false;
      }
      if (!clockwise || outline[0].y + outline[1].y >= outline[2].y + outline[3].y)
        throw InputError(name + ": its 4 corners must be top-left, top-right, bottom-right, bottom-left (a convex "
                                "quadrilateral, clockwise on screen)");
    }
    const size_t pixels = rasterize(outline, width, height).pixels.size();
    if (pixels < static_cast<size_t>(kMinRegionPixels))
      throw InputError(name + " covers " + std::to_string(pixels) + " pixels, fewer than the " +
                       std::to_string(kMinRegionPixels) + " a fit needs");
  }
}

}  // namespace facsimile::motion
