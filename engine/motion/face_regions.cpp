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
    const size_t pixels = rasterize(outline, width, height).pixels.size();
    if (pixels < static_cast<size_t>(kMinRegionPixels))
      throw InputError(name + " covers " + std::to_string(pixels) + " pixels, fewer than the " +
                       std::to_string(kMinRegionPixels) + " a fit needs");
  }
}

}  // namespace facsimile::motion
