// The 68 -> 39 mapping: every index where landmark_map.h says, lid midpoints as the
// mean of their two iBUG points, the jaw resampled by arc length, and left/right the
// subject's (iBUG's first eye, on the image's left, is our eye_right).
#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "fit/landmark_map.h"

namespace facsimile::fit {
namespace {

IbugPoints numbered() {
  IbugPoints p{};
  for (int i = 0; i < kIbugPointCount; ++i) p[i] = {float(i), float(1000 + 3 * i)};
  return p;
}

glm::vec2 at(const FittingPoints& f, std::string_view name) { return f[fittingIndex(name)]; }

TEST(FitLandmarkMap, FeatureIndices) {
  const IbugPoints p = numbered();
  const FittingPoints f = fittingPointsFromIbug(p);
  const std::pair<std::string_view, int> single[] = {
      {"brow_right_inner", 21}, {"brow_right_middle", 19}, {"brow_right_outer", 17}, {"brow_left_inner", 22},
      {"brow_left_middle", 24}, {"brow_left_outer", 26},   {"eye_right_inner", 39},  {"eye_right_outer", 36},
      {"eye_left_inner", 42},   {"eye_left_outer", 45},    {"nose_bridge", 27},      {"nose_tip", 30},
      {"nose_right_wing", 31},  {"nose_left_wing", 35},    {"nose_base", 33},        {"mouth_right_corner", 48},
      {"mouth_left_corner", 54}, {"upper_lip_right_peak", 50}, {"upper_lip_left_peak", 52}, {"upper_lip_outer", 51},
      {"lower_lip_outer", 57},  {"upper_lip_inner", 62},   {"lower_lip_inner", 66},
  };
  for (const auto& [name, index] : single) EXPECT_EQ(at(f, name), p[index]) << name;
  EXPECT_EQ(at(f, "eye_right_top"), 0.5f * (p[37] + p[38]));
  EXPECT_EQ(at(f, "eye_right_bottom"), 0.5f * (p[40] + p[41]));
  EXPECT_EQ(at(f, "eye_left_top"), 0.5f * (p[43] + p[44]));
  EXPECT_EQ(at(f, "eye_left_bottom"), 0.5f * (p[46] + p[47]));
}

TEST(FitLandmarkMap, JawResampledByArcLength) {
  IbugPoints p = numbered();
  // A jaw bent at point 8 with uneven spacing: 0..8 one unit apart, 8..16 three.
  for (int i = 0; i <= 8; ++i) p[i] = {float(i), 0.0f};
  for (int i = 9; i <= 16; ++i) p[i] = {8.0f, float(3 * (i - 8))};
  const FittingPoints f = fittingPointsFromIbug(p);  // total length 8 + 24 = 32
  EXPECT_EQ(f[0], p[0]);
  EXPECT_NEAR(glm::length(f[11] - p[16]), 0.0f, 1e-5f);
  for (int k = 0; k < kContourPointCount; ++k) {
    const float s = 32.0f * k / 11.0f;
    const glm::vec2 expected = s <= 8.0f ? glm::vec2(s, 0.0f) : glm::vec2(8.0f, s - 8.0f);
    EXPECT_NEAR(glm::length(f[k] - expected), 0.0f, 1e-4f) << "contour " << k;
  }
  ContourFractions uneven = evenContourFractions();
  uneven[1] = 0.25f;  // 8 units along: the corner
  EXPECT_NEAR(glm::length(fittingPointsFromIbug(p, uneven)[1] - p[8]), 0.0f, 1e-4f);
}

// A face as dlib marks one: the subject's right eye (36-41) on the image's left.
TEST(FitLandmarkMap, LeftIsTheSubjectsLeft) {
  IbugPoints p{};
  for (int i = 0; i < kIbugPointCount; ++i) p[i] = {200.0f, 200.0f};
  for (int i = 36; i <= 41; ++i) p[i] = {150.0f + i - 36, 180.0f};  // image left
  for (int i = 42; i <= 47; ++i) p[i] = {250.0f + i - 42, 180.0f};  // image right
  p[48] = {160.0f, 300.0f};
  p[54] = {240.0f, 300.0f};
  const FittingPoints f = fittingPointsFromIbug(p);
  EXPECT_LT(at(f, "eye_right_inner").x, at(f, "eye_left_inner").x);
  EXPECT_LT(at(f, "mouth_right_corner").x, at(f, "mouth_left_corner").x);
}

}  // namespace
}  // namespace facsimile::fit
