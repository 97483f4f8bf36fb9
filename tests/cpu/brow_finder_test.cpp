// The brows found on the image (motion/brow_finder.h) on a drawn face: a dark band
// over the eye is found at its row from an outline placed a few pixels off, the
// eye's own dark lashes under it do not count, and plain skin gives none.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "motion/anthropometric.h"
#include "motion/brow_finder.h"

using namespace facsimile::motion;

namespace {

const FaceBox kBox{40, 30, 140, 160};

// Skin with a faint texture, the eye's lash line along its quad's top edge, and a
// brow band 6 rows tall centred on `browRow` (none for a negative one).
cv::Mat drawFace(int browRow) {
  cv::Mat img(220, 220, CV_8UC1);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) img.at<uchar>(y, x) = static_cast<uchar>(170 + (x * 7 + y * 13) % 5);
  const auto eye = anthropometricRegions(kBox)[RegionId::EyeLeft];
  for (int x = static_cast<int>(eye[0].x); x <= static_cast<int>(eye[1].x); ++x) {
    for (int y = static_cast<int>(eye[0].y); y <= static_cast<int>(eye[0].y) + 2; ++y) img.at<uchar>(y, x) = 40;
    if (browRow >= 0)
      for (int y = browRow - 3; y <= browRow + 2; ++y) img.at<uchar>(y, x) = 110;
  }
  return img;
}

}  // namespace

TEST(BrowFinder, FindsTheBrowsBandOverTheEye) {
  const FaceRegions regions = anthropometricRegions(kBox);
  const auto& eye = regions[RegionId::EyeLeft];
  const int browRow = static_cast<int>(eye[0].y) - 14;
  const auto row = findBrowRow(drawFace(browRow), regions[RegionId::BrowLeft], eye, kBox.height);
  ASSERT_TRUE(row.has_value());
  EXPECT_NEAR(*row, browRow, 1.0);
  // The outline moved there, its shape kept.
  const auto moved = browOnRow(regions[RegionId::BrowLeft], *row);
  double minY = moved[0].y, maxY = minY;
  for (const Point& p : moved) minY = std::min(minY, p.y), maxY = std::max(maxY, p.y);
  EXPECT_NEAR(0.5 * (minY + maxY), *row, 1e-9);
  EXPECT_NEAR(moved[0].x, regions[RegionId::BrowLeft][0].x, 1e-9);
}

TEST(BrowFinder, TheEyesLashesAreNoBrow) {
  const FaceRegions regions = anthropometricRegions(kBox);
  // No brow drawn: the lash line at the eye's top edge is below the search.
  EXPECT_FALSE(findBrowRow(drawFace(-1), regions[RegionId::BrowLeft], regions[RegionId::EyeLeft], kBox.height));
}

TEST(BrowFinder, BadInputsGiveNone) {
  const FaceRegions regions = anthropometricRegions(kBox);
  EXPECT_FALSE(findBrowRow(cv::Mat(), regions[RegionId::BrowLeft], regions[RegionId::EyeLeft], kBox.height));
  cv::Mat colour(220, 220, CV_8UC3, cv::Scalar(170, 170, 170));
  EXPECT_FALSE(findBrowRow(colour, regions[RegionId::BrowLeft], regions[RegionId::EyeLeft], kBox.height));
  // An eye at the frame's top: the search would leave the frame.
  std::vector<Point> high = regions[RegionId::EyeLeft];
  for (Point& p : high) p.y -= 60;
  EXPECT_FALSE(findBrowRow(drawFace(-1), regions[RegionId::BrowLeft], high, kBox.height));
}
