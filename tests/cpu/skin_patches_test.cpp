// The skin patches (motion/skin_patches.h) on drawn skin: a smooth pseudo-random
// texture (value noise) whose patches are found where their neutral picture matches best, to a
// fraction of a pixel, however the face's quad carries them; a patch of skin that
// moves alone (the chin raised, the cheeks raised) reports its own motion and the
// others none. And the non-negative fit that tells AUs apart (motion/non_negative_fit.h).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/error.h"
#include "motion/affine_map.h"
#include "motion/anthropometric.h"
#include "motion/non_negative_fit.h"
#include "motion/skin_patches.h"

using namespace facsimile;
using namespace facsimile::motion;

namespace {

constexpr int kSize = 240;
const FaceBox kBox{50, 30, 140, 160};

// A smooth texture without repeats: value noise (a pseudo-random value at every
// 3 px of a lattice, bilinear between them), as skin's pores and shading are.
double lattice(int i, int j) {
  const uint32_t h = (static_cast<uint32_t>(i) * 73856093u) ^ (static_cast<uint32_t>(j) * 19349663u);
  return static_cast<double>((h ^ (h >> 13)) * 1274126177u % 1000u) / 1000.0;
}
double texture(double x, double y) {
  constexpr double kStep = 3.0;
  const double u = x / kStep + 1000.0, v = y / kStep + 1000.0;
  const int i = static_cast<int>(std::floor(u)), j = static_cast<int>(std::floor(v));
  const double fu = u - i, fv = v - j;
  const double top = lattice(i, j) * (1 - fu) + lattice(i + 1, j) * fu;
  const double bottom = lattice(i, j + 1) * (1 - fu) + lattice(i + 1, j + 1) * fu;
  return 60.0 + 120.0 * (top * (1 - fv) + bottom * fv);
}

// The skin, everything moved by (dx, dy), and inside `moved` (a box) by (mx, my) more.
struct Box {
  double x0, y0, x1, y1;
};
ImageF drawSkin(double dx, double dy, Box moved = {0, 0, 0, 0}, double mx = 0.0, double my = 0.0) {
  ImageF img(kSize, kSize, 1, 0.0f);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const bool inside = x >= moved.x0 && x < moved.x1 && y >= moved.y0 && y < moved.y1;
      const double sx = x - dx - (inside ? mx : 0.0), sy = y - dy - (inside ? my : 0.0);
      img.at(x, y) = static_cast<float>(texture(sx, sy));
    }
  return img;
}

std::vector<Point> shifted(std::vector<Point> quad, double dx, double dy) {
  for (Point& p : quad) p.x += dx, p.y += dy;
  return quad;
}

SkinPatches learnt(const FaceRegions& regions) {
  SkinPatches patches(regions);
  for (int i = 0; i < 5; ++i) patches.learn(drawSkin(0, 0), regions[RegionId::Face]);
  patches.finishLearning();
  return patches;
}

TEST(SkinPatches, AtRestEveryPatchIsWhereTheFaceCarriesIt) {
  const FaceRegions regions = anthropometricRegions(kBox);
  const SkinPatches patches = learnt(regions);
  ASSERT_TRUE(patches.learnt());
  // Within a tenth of a pixel: the parabola through an uneven peak's neighbours
  // puts its top that far off.
  for (const auto& look : patches.look(drawSkin(0, 0), regions[RegionId::Face])) {
    EXPECT_NEAR(look.shift.x, 0.0, 0.12);
    EXPECT_NEAR(look.shift.y, 0.0, 0.12);
    EXPECT_GT(look.similarity, 0.99);
  }
}

TEST(SkinPatches, TheHeadsMotionCarriedByTheQuadIsNoPatchMotion) {
  const FaceRegions regions = anthropometricRegions(kBox);
  const SkinPatches patches = learnt(regions);
  for (const auto& look : patches.look(drawSkin(3.0, -2.0), shifted(regions[RegionId::Face], 3.0, -2.0))) {
    EXPECT_NEAR(look.shift.x, 0.0, 0.15);
    EXPECT_NEAR(look.shift.y, 0.0, 0.15);
  }
}

TEST(SkinPatches, SkinThatMovesAloneIsFoundToAFractionOfAPixel) {
  const FaceRegions regions = anthropometricRegions(kBox);
  const SkinPatches patches = learnt(regions);
  // The chin's skin up by 2.4 px, nothing else.
  const Point chin = patches.centreAtStart(SkinPatch::Chin);
  const Box around{chin.x - 30, chin.y - 20, chin.x + 30, chin.y + 20};
  const auto looks = patches.look(drawSkin(0, 0, around, 0.0, -2.4), regions[RegionId::Face]);
  EXPECT_NEAR(looks[static_cast<int>(SkinPatch::Chin)].shift.y, -2.4, 0.25);
  EXPECT_NEAR(looks[static_cast<int>(SkinPatch::Chin)].shift.x, 0.0, 0.25);
  for (SkinPatch p : {SkinPatch::CheekLeft, SkinPatch::CheekRight, SkinPatch::WingLeft, SkinPatch::WingRight}) {
    EXPECT_NEAR(looks[static_cast<int>(p)].shift.y, 0.0, 0.15) << static_cast<int>(p);
  }
  // found(): the patch's place in the image, its shift carried by the quad.
  const Point at = patches.found(SkinPatch::Chin, looks[static_cast<int>(SkinPatch::Chin)],
                                 fitAffineMap(regions[RegionId::Face], regions[RegionId::Face]));
  EXPECT_NEAR(at.y, chin.y - 2.4, 0.25);
}

TEST(SkinPatches, TheChinIsLookedForFurtherThanTheRest) {
  const FaceRegions regions = anthropometricRegions(kBox);
  const SkinPatches patches = learnt(regions);
  // A jaw's drop: the chin 12 px down, beyond the other patches' reach (3.5% of the face).
  const Point chin = patches.centreAtStart(SkinPatch::Chin);
  const Box around{chin.x - 40, chin.y - 25, chin.x + 40, static_cast<double>(kSize)};
  const auto looks = patches.look(drawSkin(0, 0, around, 0.0, 12.0), regions[RegionId::Face]);
  EXPECT_NEAR(looks[static_cast<int>(SkinPatch::Chin)].shift.y, 12.0, 0.3);
}

TEST(NonNegativeFit, OneColumnsMeasuresAreThatColumn) {
  const std::vector<std::vector<double>> columns{{0.0184, 0.0114}, {0.0107, 0.031}};
  auto share = nonNegativeFit({0.0184, 0.0114}, columns);
  EXPECT_NEAR(share[0], 1.0, 1e-9);
  EXPECT_NEAR(share[1], 0.0, 1e-9);
  share = nonNegativeFit({0.5 * 0.0107, 0.5 * 0.031}, columns);
  EXPECT_NEAR(share[0], 0.0, 1e-9);
  EXPECT_NEAR(share[1], 0.5, 1e-9);
}

TEST(NonNegativeFit, AMixIsBothAndNothingIsNegative) {
  const std::vector<std::vector<double>> columns{{0.0184, 0.0114}, {0.0107, 0.031}};
  auto share = nonNegativeFit({0.0184 + 0.0107, 0.0114 + 0.031}, columns);
  EXPECT_NEAR(share[0], 1.0, 1e-9);
  EXPECT_NEAR(share[1], 1.0, 1e-9);
  // Measures no mix of positive shares reaches: the nearest is a single column, or none.
  share = nonNegativeFit({-0.01, -0.02}, columns);
  EXPECT_EQ(share, (std::vector<double>{0.0, 0.0}));
  share = nonNegativeFit({0.03, 0.0}, columns);
  EXPECT_GT(share[0], 0.0);
  EXPECT_EQ(share[1], 0.0);
}

TEST(NonNegativeFit, FewerColumnsWhereTheyFitAsWell) {
  // Three columns in two measures fit any positive point exactly with two of them;
  // a point on one column's ray is that column alone.
  const std::vector<std::vector<double>> columns{{1.0, 0.0}, {0.0, 1.0}, {1.0, 1.0}};
  const auto share = nonNegativeFit({0.7, 0.7}, columns);
  EXPECT_NEAR(share[2], 0.7, 1e-9);
  EXPECT_EQ(share[0], 0.0);
  EXPECT_EQ(share[1], 0.0);
}

TEST(NonNegativeFit, RefusesColumnsOfAnotherLengthOrTooMany) {
  EXPECT_THROW(nonNegativeFit({1.0, 2.0}, {{1.0}}), Error);
  EXPECT_THROW(nonNegativeFit({1.0}, std::vector<std::vector<double>>(9, {1.0})), Error);
}

}  // namespace
