#include "fit/landmark_map.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include <glm/geometric.hpp>

#include "core/error.h"

namespace facsimile::fit {

namespace {

// iBUG 300-W indices, 0-based (the markup's figure numbers them from 1).
constexpr int kJawFirst = 0, kJawLast = 16;

glm::vec2 mean(const IbugPoints& p, int a, int b) { return 0.5f * (p[a] + p[b]); }

// The point at arc-length fraction t along the jaw polyline 0..16.
glm::vec2 alongJaw(const IbugPoints& p, float t) {
  float total = 0.0f;
  for (int i = kJawFirst; i < kJawLast; ++i) total += glm::length(p[i + 1] - p[i]);
  if (total <= 0.0f) return p[kJawFirst];
  float want = std::clamp(t, 0.0f, 1.0f) * total;
  for (int i = kJawFirst; i < kJawLast; ++i) {
    const float step = glm::length(p[i + 1] - p[i]);
    if (want <= step || i == kJawLast - 1) return step > 0.0f ? p[i] + (p[i + 1] - p[i]) * std::min(1.0f, want / step) : p[i];
    want -= step;
  }
  return p[kJawLast];
}

}  // namespace

ContourFractions evenContourFractions() {
  ContourFractions f{};
  for (int k = 0; k < kContourPointCount; ++k) f[k] = static_cast<float>(k) / (kContourPointCount - 1);
  return f;
}

int fittingIndex(std::string_view name) {
  for (int i = 0; i < face::kFittingPointCount; ++i)
    if (face::kFittingPoints[i] == name) return i;
  throw Error("no fitting point named '" + std::string(name) + "'");
}

FittingPoints fittingPointsFromIbug(const IbugPoints& p, const ContourFractions& contour) {
  FittingPoints out{};
  for (int k = 0; k < kContourPointCount; ++k) out[k] = alongJaw(p, contour[k]);
  const std::pair<std::string_view, glm::vec2> named[] = {
      {"brow_right_inner", p[21]},  {"brow_right_middle", p[19]}, {"brow_right_outer", p[17]},
      {"brow_left_inner", p[22]},   {"brow_left_middle", p[24]},  {"brow_left_outer", p[26]},
      {"eye_right_inner", p[39]},   {"eye_right_outer", p[36]},   {"eye_right_top", mean(p, 37, 38)},
      {"eye_right_bottom", mean(p, 40, 41)},
      {"eye_left_inner", p[42]},    {"eye_left_outer", p[45]},    {"eye_left_top", mean(p, 43, 44)},
      {"eye_left_bottom", mean(p, 46, 47)},
      {"nose_bridge", p[27]},       {"nose_tip", p[30]},          {"nose_right_wing", p[31]},
      {"nose_left_wing", p[35]},    {"nose_base", p[33]},
      {"mouth_right_corner", p[48]}, {"mouth_left_corner", p[54]}, {"upper_lip_right_peak", p[50]},
      {"upper_lip_left_peak", p[52]}, {"upper_lip_outer", p[51]}, {"lower_lip_outer", p[57]},
      {"upper_lip_inner", p[62]},   {"lower_lip_inner", p[66]},
  };
  static_assert(std::size(named) + kContourPointCount == face::kFittingPointCount);
  for (const auto& [name, point] : named) out[fittingIndex(name)] = point;
  return out;
}

}  // namespace facsimile::fit
