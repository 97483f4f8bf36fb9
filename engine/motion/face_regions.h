// The six regions the paper tracks (§4.3-4.4): the face and the two eyes as
// quadrilaterals, the two brows and the mouth as mask outlines (polygons). Left and
// right are the subject's own.
#pragma once

#include <array>
#include <string_view>
#include <vector>

#include "motion/model.h"
#include "motion/region_pixels.h"

namespace facsimile::motion {

enum class RegionId { Face, EyeLeft, EyeRight, BrowLeft, BrowRight, Mouth };
constexpr int kRegionCount = 6;
constexpr std::array<RegionId, kRegionCount> kRegions = {RegionId::Face,     RegionId::EyeLeft,   RegionId::EyeRight,
                                                          RegionId::BrowLeft, RegionId::BrowRight, RegionId::Mouth};
// A region needs this many pixels for its model to be worth fitting (8 parameters
// from 2 equations a pixel, with room for noise).
constexpr int kMinRegionPixels = 30;

std::string_view regionName(RegionId id);  // face, eye_left, eye_right, brow_left, brow_right, mouth
bool parseRegionName(std::string_view name, RegionId& id);
// Planar for the face, affine for the eyes, affine + curvature for brows and mouth.
ModelKind modelFor(RegionId id);
// Face and eyes are quadrilaterals (four corners); brows and mouth are outlines.
bool isQuad(RegionId id);

struct FaceRegions {
  std::array<std::vector<Point>, kRegionCount> outlines;

  std::vector<Point>& operator[](RegionId id) { return outlines[static_cast<int>(id)]; }
  const std::vector<Point>& operator[](RegionId id) const { return outlines[static_cast<int>(id)]; }
};

// A quad's height: the mean length of its left (0-3) and right (1-2) edges.
double quadHeight(const std::vector<Point>& quad);

// Throws InputError naming `source`, the region and what is wrong: a quad without
// four corners in the order top-left, top-right, bottom-right, bottom-left (convex),
// an outline with fewer than three points, a point that is not finite or lies
// outside the width×height image, or fewer than kMinRegionPixels pixels.
void validateRegions(const FaceRegions& regions, int width, int height, std::string_view source);

}  // namespace facsimile::motion
