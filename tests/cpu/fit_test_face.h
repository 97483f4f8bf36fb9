// A small stand-in for the generic face in the fit, texture and glTF tests: a regular
// grid over the face (0.05 face units a step, 33 × 41 vertices), triangulated
// counter-clockwise from +z, with a domed depth, uvs from its frontal bounding box
// (v down), the 39 fitting points on grid vertices at plausible places, and parts
// marked round the brows, lids and lips. Header-only: each test includes it.
#pragma once

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>

#include "face/face_mesh.h"
#include "face/feature_points.h"

namespace facsimile::testing {

inline constexpr int kGridColumns = 33, kGridRows = 41;
inline constexpr float kGridStep = 0.05f, kGridLeft = -0.8f, kGridBottom = -1.1f;

// The 39 fitting points, in kFittingPoints' order, on grid positions.
inline std::array<glm::vec2, face::kFittingPointCount> testFacePoints() {
  std::array<glm::vec2, face::kFittingPointCount> p{};
  for (int k = 0; k < 12; ++k) {  // the contour: an ellipse from the right temple round the chin
    const double phi = M_PI + k * M_PI / 11.0;
    p[k] = {static_cast<float>(0.75 * std::cos(phi)), static_cast<float>(0.25 + 1.25 * std::sin(phi))};
  }
  const glm::vec2 named[] = {
      {-0.15f, 0.40f}, {-0.30f, 0.45f}, {-0.50f, 0.40f},                  // right brow: inner, middle, outer
      {0.15f, 0.40f},  {0.30f, 0.45f},  {0.50f, 0.40f},                   // left brow
      {-0.15f, 0.25f}, {-0.45f, 0.25f}, {-0.30f, 0.30f}, {-0.30f, 0.20f}, // right eye: inner, outer, top, bottom
      {0.15f, 0.25f},  {0.45f, 0.25f},  {0.30f, 0.30f},  {0.30f, 0.20f},  // left eye
      {0.0f, 0.25f},   {0.0f, -0.15f},  {-0.15f, -0.20f}, {0.15f, -0.20f}, {0.0f, -0.30f},  // nose
      {-0.25f, -0.55f}, {0.25f, -0.55f}, {-0.10f, -0.45f}, {0.10f, -0.45f},                  // mouth corners, peaks
      {0.0f, -0.50f},  {0.0f, -0.70f},  {0.0f, -0.55f},  {0.0f, -0.60f},  // upper/lower outer, upper/lower inner
  };
  for (int i = 0; i < 27; ++i) p[12 + i] = named[i];
  // Onto the grid.
  for (glm::vec2& q : p) {
    q.x = kGridLeft + kGridStep * std::round((q.x - kGridLeft) / kGridStep);
    q.y = kGridBottom + kGridStep * std::round((q.y - kGridBottom) / kGridStep);
  }
  return p;
}

inline face::FaceMesh testFace() {
  face::FaceMesh m;
  for (int j = 0; j < kGridRows; ++j)
    for (int i = 0; i < kGridColumns; ++i) {
      const float x = kGridLeft + kGridStep * i, y = kGridBottom + kGridStep * j;
      const float dome = std::max(0.0f, 1.0f - (x / 0.9f) * (x / 0.9f) - ((y + 0.05f) / 1.2f) * ((y + 0.05f) / 1.2f));
      const float nose = 0.15f * std::exp(-(x * x) / 0.01f - ((y + 0.05f) * (y + 0.05f)) / 0.04f);
      m.positions.push_back({x, y, 0.5f * std::sqrt(dome) + nose});
      m.uvs.push_back({static_cast<float>(i) / (kGridColumns - 1), 1.0f - static_cast<float>(j) / (kGridRows - 1)});
      m.parts.push_back(face::Part::Skin);
    }
  auto index = [](int i, int j) { return static_cast<uint32_t>(j * kGridColumns + i); };
  for (int j = 0; j + 1 < kGridRows; ++j)
    for (int i = 0; i + 1 < kGridColumns; ++i) {
      const uint32_t a = index(i, j), b = index(i + 1, j), c = index(i + 1, j + 1), d = index(i, j + 1);
      m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
    }
  const auto points = testFacePoints();
  for (int k = 0; k < face::kFittingPointCount; ++k) {
    const int i = static_cast<int>(std::lround((points[k].x - kGridLeft) / kGridStep));
    const int j = static_cast<int>(std::lround((points[k].y - kGridBottom) / kGridStep));
    m.features.push_back({std::string(face::kFittingPoints[k]), index(i, j)});
  }
  // Parts: lids above / below each eye's corner line, lips above / below the inner line.
  for (size_t v = 0; v < m.positions.size(); ++v) {
    const glm::vec2 p(m.positions[v]);
    for (float side : {-1.0f, 1.0f}) {
      const glm::vec2 centre(0.30f * side, 0.25f);
      const glm::vec2 d = (p - centre) / glm::vec2(0.16f, 0.08f);
      if (glm::dot(d, d) <= 1.0f) m.parts[v] = p.y >= 0.25f ? face::Part::UpperLid : face::Part::LowerLid;
      if (std::abs(p.x - 0.33f * side) < 0.2f && std::abs(p.y - 0.42f) < 0.04f) m.parts[v] = face::Part::Brow;
    }
    if (std::abs(p.x) < 0.22f && p.y <= -0.45f && p.y >= -0.70f) m.parts[v] = p.y >= -0.55f ? face::Part::UpperLip : face::Part::LowerLip;
  }
  return m;
}

}  // namespace facsimile::testing

namespace facsimile::testing {

// A 68-point iBUG 300-W markup whose 68 -> 39 mapping (fit/landmark_map.h) gives
// back `p` (the contour up to resampling): the points in between are interpolated.
inline std::array<glm::vec2, 68> ibugFromFitting(const std::array<glm::vec2, face::kFittingPointCount>& p) {
  auto at = [&](std::string_view name) {
    for (int i = 0; i < face::kFittingPointCount; ++i)
      if (face::kFittingPoints[i] == name) return p[i];
    return glm::vec2(0.0f);
  };
  auto mid = [](glm::vec2 a, glm::vec2 b) { return 0.5f * (a + b); };
  std::array<glm::vec2, 68> q{};
  // The jaw: the 12 contour points resampled at 17 equal steps of arc length.
  std::array<float, 12> along{};
  for (int k = 1; k < 12; ++k) along[k] = along[k - 1] + glm::length(p[k] - p[k - 1]);
  for (int j = 0; j <= 16; ++j) {
    const float s = along[11] * j / 16.0f;
    int k = 0;
    while (k < 10 && along[k + 1] < s) ++k;
    const float t = (s - along[k]) / std::max(along[k + 1] - along[k], 1e-9f);
    q[j] = p[k] + (p[k + 1] - p[k]) * std::clamp(t, 0.0f, 1.0f);
  }
  q[17] = at("brow_right_outer"), q[19] = at("brow_right_middle"), q[21] = at("brow_right_inner");
  q[18] = mid(q[17], q[19]), q[20] = mid(q[19], q[21]);
  q[22] = at("brow_left_inner"), q[24] = at("brow_left_middle"), q[26] = at("brow_left_outer");
  q[23] = mid(q[22], q[24]), q[25] = mid(q[24], q[26]);
  q[27] = at("nose_bridge"), q[30] = at("nose_tip");
  q[28] = q[27] + (q[30] - q[27]) / 3.0f, q[29] = q[27] + (q[30] - q[27]) * (2.0f / 3.0f);
  q[31] = at("nose_right_wing"), q[33] = at("nose_base"), q[35] = at("nose_left_wing");
  q[32] = mid(q[31], q[33]), q[34] = mid(q[33], q[35]);
  for (const char* side : {"right", "left"}) {
    const std::string s(side);
    const glm::vec2 inner = at("eye_" + s + "_inner"), outer = at("eye_" + s + "_outer");
    const glm::vec2 top = at("eye_" + s + "_top"), bottom = at("eye_" + s + "_bottom"), step = 0.15f * (outer - inner);
    if (s == "right") q[36] = outer, q[37] = top + step, q[38] = top - step, q[39] = inner, q[40] = bottom - step, q[41] = bottom + step;
    else q[42] = inner, q[43] = top - step, q[44] = top + step, q[45] = outer, q[46] = bottom + step, q[47] = bottom - step;
  }
  q[48] = at("mouth_right_corner"), q[50] = at("upper_lip_right_peak"), q[51] = at("upper_lip_outer");
  q[52] = at("upper_lip_left_peak"), q[54] = at("mouth_left_corner"), q[57] = at("lower_lip_outer");
  q[49] = mid(q[48], q[50]), q[53] = mid(q[52], q[54]);
  q[56] = mid(q[57], q[54]), q[55] = mid(q[56], q[54]), q[58] = mid(q[57], q[48]), q[59] = mid(q[58], q[48]);
  q[60] = q[48], q[62] = at("upper_lip_inner"), q[64] = q[54], q[66] = at("lower_lip_inner");
  q[61] = mid(q[60], q[62]), q[63] = mid(q[62], q[64]), q[65] = mid(q[64], q[66]), q[67] = mid(q[66], q[60]);
  return q;
}

}  // namespace facsimile::testing
