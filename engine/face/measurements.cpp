// The measurements of measurements.h: every one a difference of named points
// projected on the face frame (x from the right temple to the left, up from the nose
// bridge to the hairline made orthogonal to x, forward = x × up).
#include "face/measurements.h"

#include <glm/geometric.hpp>

#include <string>

#include "core/error.h"

namespace facsimile::face {

FaceMeasurements measure(const FaceMesh& mesh, std::span<const glm::vec3> positions) {
  if (positions.size() != mesh.vertexCount())
    throw Error("measure: " + std::to_string(positions.size()) + " positions for a mesh of " +
                std::to_string(mesh.vertexCount()));
  auto at = [&](const std::string& name) { return positions[mesh.vertex(name)]; };
  const glm::vec3 x = glm::normalize(at("contour_11") - at("contour_00"));
  const glm::vec3 rise = at("forehead_top") - at("nose_bridge");
  const glm::vec3 up = glm::normalize(rise - glm::dot(rise, x) * x);
  const glm::vec3 forward = glm::cross(x, up);

  FaceMeasurements m;
  for (const char* side : {"left", "right"}) {
    const std::string s = side;
    EyeMeasurements& e = s == "left" ? m.left : m.right;
    const glm::vec3 centre = at("eyeball_" + s + "_centre");
    e.eyeLid = glm::dot(at("eye_" + s + "_top") - centre, up);
    e.eyeHeight = glm::dot(at("eye_" + s + "_top") - at("eye_" + s + "_bottom"), up);
    e.browHeight = glm::dot(at("brow_" + s + "_middle") - centre, up);
  }
  const glm::vec3 l1 = at("upper_lip_inner"), l2 = at("lower_lip_inner");
  const glm::vec3 cl = at("mouth_left_corner"), cr = at("mouth_right_corner");
  const glm::vec3 mid = 0.5f * (l1 + l2), corners = 0.5f * (cl + cr);
  m.sx = glm::dot(cl - cr, x);
  m.sxLeft = glm::dot(cl - mid, x);
  m.sxRight = glm::dot(mid - cr, x);
  m.sy = glm::dot(l1 - l2, up);
  m.syUpper = glm::dot(l1 - corners, up);
  m.syLower = glm::dot(corners - l2, up);
  m.cornerLeft = glm::dot(cl - mid, up);
  m.cornerRight = glm::dot(cr - mid, up);
  m.sz = glm::dot(mid - corners, forward);
  m.szUpper = glm::dot(l1 - corners, forward);
  m.szLower = glm::dot(l2 - corners, forward);
  return m;
}

}  // namespace facsimile::face
