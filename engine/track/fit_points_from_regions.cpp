#include "track/fit_points_from_regions.h"

#include <algorithm>
#include <initializer_list>
#include <string>
#include <vector>

#include "fit/photo_fit.h"

namespace facsimile::track {

namespace {

// The centre of the bounding box of some points (x, y).
template <typename Points, typename Get>
glm::dvec2 boxCentre(const Points& points, Get get) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& p : points) {
    const glm::dvec2 q = get(p);
    x0 = std::min(x0, q.x), x1 = std::max(x1, q.x);
    y0 = std::min(y0, q.y), y1 = std::max(y1, q.y);
  }
  return {0.5 * (x0 + x1), 0.5 * (y0 + y1)};
}

glm::dvec2 regionCentre(const std::vector<motion::Point>& outline) {
  return boxCentre(outline, [](const motion::Point& p) { return glm::dvec2(p.x, p.y); });
}

glm::dvec2 meshCentre(const face::FaceMesh& m, std::initializer_list<std::string> names) {
  return boxCentre(names, [&](const std::string& n) {
    const glm::vec3& p = m.point(n);
    return glm::dvec2(p.x, p.y);
  });
}

}  // namespace

fit::FittingPoints fittingPointsFromRegions(const motion::FaceRegions& regions, const face::FaceMesh& generic) {
  using motion::RegionId;
  // Each region is a box round its feature (an eye with its lids' travel, a brow's
  // band, the lips' outline): its centre is the feature's box centre.
  std::vector<glm::dvec2> model, image;
  for (const char* side : {"left", "right"}) {
    const std::string eye = std::string("eye_") + side + "_", brow = std::string("brow_") + side + "_";
    const bool left = side[0] == 'l';
    model.push_back(meshCentre(generic, {eye + "inner", eye + "outer", eye + "top", eye + "bottom"}));
    image.push_back(regionCentre(regions[left ? RegionId::EyeLeft : RegionId::EyeRight]));
    model.push_back(meshCentre(generic, {brow + "inner", brow + "middle", brow + "outer"}));
    image.push_back(regionCentre(regions[left ? RegionId::BrowLeft : RegionId::BrowRight]));
  }
  model.push_back(meshCentre(generic, {"mouth_right_corner", "mouth_left_corner", "upper_lip_right_peak",
                                       "upper_lip_left_peak", "upper_lip_outer", "lower_lip_outer"}));
  image.push_back(regionCentre(regions[RegionId::Mouth]));
  const fit::Affine2 map = fit::fitAffine(model, image);
  fit::FittingPoints points{};
  for (int i = 0; i < face::kFittingPointCount; ++i) {
    const glm::vec3& p = generic.point(face::kFittingPoints[i]);
    const glm::dvec2 q = map.apply({p.x, p.y});
    points[i] = {static_cast<float>(q.x), static_cast<float>(q.y)};
  }
  return points;
}

}  // namespace facsimile::track
