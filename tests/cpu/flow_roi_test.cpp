// flow/roi.h's geometry: the region around a box (grown, aligned, clamped, large
// enough), its checks, each pyramid level's crop, and the placement of a cropped
// field into the full frame with NaN outside.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "flow/params.h"
#include "flow/roi.h"

using namespace facsimile;
using namespace facsimile::flow;

namespace {
const FlowParams kFacsimile = preset("facsimile");
}

TEST(FlowRoi, HoldsTheBoxAndItsMarginAligned) {
  const Box box{111.9, 73.6, 327.1, 306.7};
  const Roi roi = roiAround(box, 24, 440, 330, kFacsimile);
  EXPECT_LE(roi.x, 111.9 - 24);
  EXPECT_LE(roi.y, 73.6 - 24);
  EXPECT_GE(roi.x + roi.width, 327.1 + 24);
  EXPECT_EQ(roi.y + roi.height, 330);  // clamped at the frame's bottom
  EXPECT_EQ(roi.x % 2, 0);
  EXPECT_EQ(roi.y % 2, 0);
  EXPECT_NO_THROW(checkRoi(roi, 440, 330, kFacsimile));
  EXPECT_LT(static_cast<double>(roi.width) * roi.height, 0.6 * 440 * 330);
}

TEST(FlowRoi, GrowsASmallBoxToTheSmallestRegion) {
  const int minimum = minimumRoiSide(kFacsimile);
  EXPECT_EQ(minimum, 22);  // 11 px (band-pass radius 5, n + N = 5) at level 1
  for (const Box& box : {Box{200, 150, 202, 151}, Box{0, 0, 1, 1}, Box{438, 328, 440, 330}}) {
    const Roi roi = roiAround(box, 0, 440, 330, kFacsimile);
    EXPECT_GE(roi.width, minimum);
    EXPECT_GE(roi.height, minimum);
    EXPECT_TRUE(roi.contains(0.5 * (box.minX + box.maxX), 0.5 * (box.minY + box.maxY)));
    EXPECT_NO_THROW(checkRoi(roi, 440, 330, kFacsimile));
  }
  // A box and margin larger than the frame: the whole frame.
  EXPECT_EQ(roiAround({-50, -50, 500, 400}, 40, 440, 330, kFacsimile), wholeFrame(440, 330));
}

TEST(FlowRoi, RefusesBadBoxesAndRegions) {
  const double nan = std::nan("");
  EXPECT_THROW(roiAround({nan, 0, 10, 10}, 8, 440, 330, kFacsimile), InputError);
  EXPECT_THROW(roiAround({500, 0, 510, 10}, 8, 440, 330, kFacsimile), InputError);
  EXPECT_THROW(roiAround({20, 20, 10, 10}, 8, 440, 330, kFacsimile), InputError);
  EXPECT_THROW(roiAround({20, 20, 40, 40}, -1, 440, 330, kFacsimile), InputError);
  EXPECT_THROW(checkRoi({0, 0, 441, 330}, 440, 330, kFacsimile), InputError);  // outside
  EXPECT_THROW(checkRoi({-2, 0, 100, 100}, 440, 330, kFacsimile), InputError);
  EXPECT_THROW(checkRoi({1, 0, 100, 100}, 440, 330, kFacsimile), InputError);  // odd origin
  EXPECT_THROW(checkRoi({0, 0, 21, 100}, 440, 330, kFacsimile), InputError);   // too narrow
  EXPECT_NO_THROW(checkRoi({2, 0, 22, 100}, 440, 330, kFacsimile));
  // One level: no alignment needed.
  FlowParams one = kFacsimile;
  one.levels = 1;
  EXPECT_NO_THROW(checkRoi({1, 3, 11, 11}, 440, 330, one));
}

TEST(FlowRoi, CropsTheFinestLevelsOnly) {
  const Roi roi{86, 48, 266, 282};
  EXPECT_EQ(levelRoi(roi, 440, 330, 0), roi);
  EXPECT_EQ(levelRoi(roi, 440, 330, 1), (Roi{43, 24, 133, 141}));
  EXPECT_EQ(levelRoi(roi, 440, 330, 2), (Roi{0, 0, 110, 83}));  // the whole level
  EXPECT_EQ(levelRoi(roi, 440, 330, 3), (Roi{0, 0, 55, 42}));
  // Level 1's crop ends inside the level (ceil(440/2) = 220) for any even origin.
  const Roi edge{300, 200, 140, 130};
  const Roi l1 = levelRoi(edge, 440, 330, 1);
  EXPECT_LE(l1.x + l1.width, 220);
  EXPECT_LE(l1.y + l1.height, 165);
}

TEST(FlowRoi, PlacesTheCropWithNanOutside) {
  const Roi roi{4, 2, 3, 2};
  FlowField cropped{ImageF(3, 2, 2), ImageF(3, 2, kCovarianceChannels)};
  for (size_t i = 0; i < cropped.flow.data.size(); ++i) cropped.flow.data[i] = static_cast<float>(i + 1);
  for (size_t i = 0; i < cropped.covariance.data.size(); ++i) cropped.covariance.data[i] = 0.5f * (i + 1);
  FlowField full{ImageF(10, 6, 2, 7.0f), ImageF(10, 6, kCovarianceChannels, 7.0f)};  // reused, overwritten
  placeField(cropped, roi, 10, 6, full);
  ASSERT_EQ(full.flow.width, 10);
  ASSERT_EQ(full.covariance.channels, kCovarianceChannels);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 10; ++x) {
      const bool inside = roi.contains(x, y);
      for (int c = 0; c < 2; ++c) {
        if (inside) EXPECT_EQ(full.flow.at(x, y, c), cropped.flow.at(x - 4, y - 2, c));
        else EXPECT_TRUE(std::isnan(full.flow.at(x, y, c))) << x << "," << y;
      }
      for (int c = 0; c < kCovarianceChannels; ++c) {
        if (inside) EXPECT_EQ(full.covariance.at(x, y, c), cropped.covariance.at(x - 4, y - 2, c));
        else EXPECT_TRUE(std::isnan(full.covariance.at(x, y, c)));
      }
    }
}
