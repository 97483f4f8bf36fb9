// What a deformed face must keep, shared by the Action Unit tests: every triangle of
// skin, lids and lips keeps a positive area in the frontal view (x, y), the upper
// inner lip stays strictly above the lower one and each upper lid margin at or above
// its lower margin, pair by pair along the rows (corners, shared by both rows, skipped).
#pragma once

#include <glm/vec3.hpp>

#include <string>
#include <vector>

#include "face/face_mesh.h"

namespace facsimile::face::test_support {

// One line per fault; empty when the face is sound.
inline std::vector<std::string> faults(const FaceMesh& m, const std::vector<glm::vec3>& p) {
  std::vector<std::string> out;
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    const uint32_t a = m.indices[3 * t], b = m.indices[3 * t + 1], c = m.indices[3 * t + 2];
    bool surface = true;
    for (uint32_t v : {a, b, c}) surface = surface && m.parts[v] != Part::Eyeball && m.parts[v] != Part::MouthInterior;
    if (!surface) continue;
    const double area = (double(p[b].x) - p[a].x) * (double(p[c].y) - p[a].y) - (double(p[b].y) - p[a].y) * (double(p[c].x) - p[a].x);
    if (area <= 0) out.push_back("triangle " + std::to_string(t) + " flips (area " + std::to_string(area) + ")");
  }
  auto ordered = [&](const char* upper, const char* lower, double slack) {
    const auto& u = m.row(upper);
    const auto& l = m.row(lower);
    for (size_t i = 1; i + 1 < u.size(); ++i)
      if (p[u[i]].y - p[l[i]].y < -slack)
        out.push_back(std::string(upper) + " crosses below " + lower + " at " + std::to_string(i) + " by " +
                      std::to_string(p[l[i]].y - p[u[i]].y));
  };
  ordered("mouth_inner_upper", "mouth_inner_lower", -1e-5);  // strictly above
  ordered("eye_left_margin_upper", "eye_left_margin_lower", 1e-6);
  ordered("eye_right_margin_upper", "eye_right_margin_lower", 1e-6);
  return out;
}

// "3 faults, first: ..." for a failure message.
inline std::string summary(const std::vector<std::string>& f) {
  return std::to_string(f.size()) + " faults, first: " + (f.empty() ? std::string() : f[0]);
}

}  // namespace facsimile::face::test_support
