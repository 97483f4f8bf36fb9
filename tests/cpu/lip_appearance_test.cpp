// The lips' picture (motion/lip_appearance.h) on drawn lips: two dark bands of red
// meeting at a darker line, on skin with a fixed texture. Drawn as at rest it reads
// nothing, wherever the face carries it; drawn with each lip's red thinner it reads
// each lip's thinning (the border's shift towards the line in that lip's heights);
// with the line's ends drawn higher it reads their rise, each side apart; and a
// profile shifted by a fraction of a sample is found to that fraction
// (motion/profile_shift.h).
#include "motion/lip_appearance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "motion/profile_shift.h"

using namespace facsimile;
using namespace facsimile::motion;

namespace {

constexpr int kSize = 160;
// The drawn mouth: corners at x 50 and 110 on the line y 100; the upper lip 8 px
// tall at its middle, the lower 10.
constexpr double kLeft = 50, kRight = 110, kLine = 100, kUpper = 8, kLower = 10;

struct LipsDrawing {
  double upperScale = 1, lowerScale = 1;  // each lip's red height against its neutral
  double endRise = 0;                     // both ends of the line raised (px), the left image side's only if `leftOnly`
  bool leftOnly = false;
  double dx = 0, dy = 0;  // everything moved
};

ImageF drawLips(const LipsDrawing& d) {
  ImageF img(kSize, kSize, 1, 0.0f);
  const double cx = 0.5 * (kLeft + kRight), half = 0.5 * (kRight - kLeft);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const int sx = x - static_cast<int>(std::lround(d.dx)), sy = y - static_cast<int>(std::lround(d.dy));
      const uint32_t h = static_cast<uint32_t>(sx) * 73856093u ^ static_cast<uint32_t>(sy) * 19349663u;
      float v = 170.0f + static_cast<float>(h % 9) - 4.0f;
      const double u = (x - d.dx - cx) / half;
      if (std::abs(u) < 1.0) {
        const double shape = std::sqrt(1.0 - u * u);
        // The line's ends rise as a smile's do: most at the corners, none at the middle.
        const double lift = d.endRise * u * u * (d.leftOnly && u > 0 ? 0.0 : 1.0);
        const double line = kLine + d.dy - lift;
        const double top = line - d.upperScale * kUpper * shape, bottom = line + d.lowerScale * kLower * shape;
        if (std::abs(y - line) < 1.0)
          v = 45.0f;
        else if (y > top && y < bottom)
          v = 110.0f;
      }
      img.at(x, y) = v;
    }
  return img;
}

const std::vector<Point> kFace{{20, 20}, {140, 20}, {140, 150}, {20, 150}};
const std::vector<Point> kMouth{{kLeft, kLine}, {80, kLine - kUpper}, {kRight, kLine}, {80, kLine + kLower}};

std::vector<Point> moved(std::vector<Point> quad, double dx, double dy) {
  for (Point& p : quad) p.x += dx, p.y += dy;
  return quad;
}

LipAppearance learnt() {
  LipAppearance lips(kFace, kMouth);
  for (int i = 0; i < 5; ++i) lips.learn(drawLips({}), kFace);
  lips.finishLearning();
  return lips;
}

}  // namespace

TEST(ProfileShift, FindsAFractionalShift) {
  std::vector<double> neutral(40), now(40);
  const auto edge = [](double x) { return 100.0 / (1.0 + std::exp(-(x - 20.0))); };
  for (int i = 0; i < 40; ++i) neutral[i] = edge(i), now[i] = edge(i + 1.3);  // the edge 1.3 samples earlier
  EXPECT_NEAR(profileShift(now, neutral, 10, 30, 30, 0.1), 1.3, 0.051);
  EXPECT_NEAR(profileShift(neutral, neutral, 10, 30, 30, 0.1), 0.0, 1e-9);
}

TEST(LipAppearance, AtRestReadsNothingWhereverTheFaceCarriesIt) {
  const LipAppearance lips = learnt();
  ASSERT_TRUE(lips.learnt());
  for (const auto& [dx, dy] : {std::pair{0.0, 0.0}, std::pair{3.0, -2.0}}) {
    const LipLook look = lips.look(drawLips({.dx = dx, .dy = dy}), moved(kFace, dx, dy));
    EXPECT_NEAR(look.upperThin, 0.0, 0.02) << dx;
    EXPECT_NEAR(look.lowerThin, 0.0, 0.02) << dx;
    EXPECT_NEAR(look.cornerRise[0], 0.0, 0.15) << dx;
    EXPECT_NEAR(look.cornerRise[1], 0.0, 0.15) << dx;
  }
}

TEST(LipAppearance, ReadsEachLipsThinning) {
  const LipAppearance lips = learnt();
  const LipLook look = lips.look(drawLips({.upperScale = 0.6, .lowerScale = 0.8}), kFace);
  EXPECT_NEAR(look.upperThin, 0.4, 0.08);
  EXPECT_NEAR(look.lowerThin, 0.2, 0.06);
  EXPECT_GT(look.match, 0.8);
  // Lips as thick again but the whole mouth lower in the face: no thinning.
  const LipLook lower = lips.look(drawLips({.dy = 2.0}), kFace);
  EXPECT_NEAR(lower.upperThin, 0.0, 0.03);
  EXPECT_NEAR(lower.lowerThin, 0.0, 0.03);
}

TEST(LipAppearance, ReadsTheLineEndsRiseEachSideApart) {
  const LipAppearance lips = learnt();
  const LipLook both = lips.look(drawLips({.endRise = 3.0}), kFace);
  EXPECT_GT(both.cornerRise[0], 0.8);
  EXPECT_GT(both.cornerRise[1], 0.8);
  // One side alone: the line's middle rises a little with it (the drawn lift runs
  // into the middle columns), so the other end reads a little below it.
  const LipLook left = lips.look(drawLips({.endRise = 3.0, .leftOnly = true}), kFace);
  EXPECT_GT(left.cornerRise[0], 0.8);
  EXPECT_NEAR(left.cornerRise[1], 0.0, 0.45);
  EXPECT_GT(left.cornerRise[0] - left.cornerRise[1], 1.2);
}

TEST(LipAppearance, LipsWipedOffMatchNothing) {
  const LipAppearance lips = learnt();
  ImageF flat(kSize, kSize, 1, 150.0f);
  EXPECT_LT(lips.look(flat, kFace).match, 0.5);
}

TEST(LipAppearance, ATinyMouthIsNeverRead) {
  LipAppearance lips(kFace, {{70, 100}, {74, 99}, {78, 100}, {74, 101}});
  lips.learn(drawLips({}), kFace);
  lips.finishLearning();
  EXPECT_FALSE(lips.learnt());
  const LipLook look = lips.look(drawLips({.upperScale = 0.5}), kFace);
  EXPECT_EQ(look.upperThin, 0.0);
}
