// The lips found on the image (motion/lip_finder.h) on drawn faces: skin with a
// mouth's dark line between two lips, straight or curved up at the ends as in a
// smile, in grey and in colour; its corners are found within a pixel or two, and a
// face with no mouth line gives none. Parted lips widen the dark band between them;
// the tracked face's quad finds the same lips in a float working image.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "motion/anthropometric.h"
#include "motion/lip_finder.h"

using namespace facsimile::motion;

namespace {

const cv::Rect kFace(60, 40, 160, 180);
constexpr int kLeft = 110, kRight = 170, kLineY = 185;

// Skin with a faint texture; lips a little darker from kLeft to kRight round
// kLineY, the line between them dark; `smile` lifts the line's ends by that much.
cv::Mat drawFace(bool mouth, double smile = 0.0) {
  cv::Mat img(280, 280, CV_8UC3);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const int grain = static_cast<int>((x * 7 + y * 13) % 5) - 2;
      img.at<cv::Vec3b>(y, x) = cv::Vec3b(120 + grain, 140 + grain, 190 + grain);
    }
  if (!mouth) return img;
  for (int x = kLeft; x <= kRight; ++x) {
    const double u = (x - 0.5 * (kLeft + kRight)) / (0.5 * (kRight - kLeft));
    const double line = kLineY - smile * u * u;
    for (int y = static_cast<int>(line) - 7; y <= static_cast<int>(line) + 8; ++y) {
      const double d = std::abs(y - line);
      const int lip = d < 1.5 ? 60 : 20;  // the line, then the lips' own darkening
      cv::Vec3b& p = img.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) p[c] = static_cast<uchar>(std::max(0, p[c] - lip));
    }
  }
  return img;
}

}  // namespace

TEST(LipFinder, FindsTheCornersOfAStraightMouth) {
  const auto lips = findLips(drawFace(true), kFace);
  ASSERT_TRUE(lips.has_value());
  EXPECT_NEAR(lips->left, kLeft, 2.0);
  EXPECT_NEAR(lips->right, kRight, 2.0);
  EXPECT_NEAR(lips->cornerY, kLineY, 1.5);
  EXPECT_LT(lips->top, kLineY);
  EXPECT_GT(lips->bottom, kLineY);
}

TEST(LipFinder, FollowsASmilesCurve) {
  const auto lips = findLips(drawFace(true, 6.0), kFace);
  ASSERT_TRUE(lips.has_value());
  EXPECT_NEAR(lips->left, kLeft, 2.0);
  EXPECT_NEAR(lips->right, kRight, 2.0);
  EXPECT_NEAR(lips->cornerY, kLineY - 6.0, 1.5);  // the corners up with the curve
}

TEST(LipFinder, ReadsGreyFramesAsColourOnes) {
  cv::Mat grey;
  cv::cvtColor(drawFace(true), grey, cv::COLOR_BGR2GRAY);
  const auto lips = findLips(grey, kFace);
  ASSERT_TRUE(lips.has_value());
  EXPECT_NEAR(lips->left, kLeft, 2.0);
  EXPECT_NEAR(lips->right, kRight, 2.0);
}

TEST(LipFinder, NoMouthLineNoLips) {
  EXPECT_FALSE(findLips(drawFace(false), kFace).has_value());
  // A face box off the frame's edge, and an empty frame: none, no crash.
  EXPECT_FALSE(findLips(drawFace(true), cv::Rect(270, 270, 160, 180)).has_value());
  EXPECT_FALSE(findLips(cv::Mat(), kFace).has_value());
}

namespace {

// drawFace's lips parted: a dark gap `gap` rows tall round the line.
cv::Mat drawParted(double gap) {
  cv::Mat img = drawFace(true);
  for (int x = kLeft + 4; x <= kRight - 4; ++x)
    for (int y = static_cast<int>(kLineY - gap / 2); y <= static_cast<int>(kLineY + gap / 2); ++y)
      img.at<cv::Vec3b>(y, x) = cv::Vec3b(25, 20, 30);
  return img;
}

}  // namespace

TEST(LipFinder, TheDarkBandGrowsAsTheLipsPart) {
  const auto closed = findLips(drawFace(true), kFace);
  const auto parted = findLips(drawParted(6.0), kFace);
  const auto wide = findLips(drawParted(10.0), kFace);
  ASSERT_TRUE(closed.has_value());
  ASSERT_TRUE(parted.has_value());
  ASSERT_TRUE(wide.has_value());
  EXPECT_LE(closed->darkRows, 6.0);  // the line, three rows dark, blurred
  EXPECT_NEAR(parted->darkRows - closed->darkRows, 4.0, 2.0);
  EXPECT_NEAR(wide->darkRows - parted->darkRows, 4.0, 2.0);
  // Parted, the corners are still where the lips meet.
  EXPECT_NEAR(parted->left, kLeft, 2.0);
  EXPECT_NEAR(parted->right, kRight, 2.0);
}

namespace {

// drawParted with a gap `gap` rows tall to a fraction of a row: the rows it covers
// in part are as dark as the share it covers, as a camera's pixels average it.
cv::Mat drawPartedSmoothly(double gap) {
  cv::Mat img = drawFace(true);
  const double top = kLineY - gap / 2, bottom = kLineY + gap / 2;
  for (int x = kLeft + 4; x <= kRight - 4; ++x)
    for (int y = static_cast<int>(top) - 1; y <= static_cast<int>(bottom) + 1; ++y) {
      const double covered = std::clamp(std::min(y + 1.0, bottom) - std::max<double>(y, top), 0.0, 1.0);
      cv::Vec3b& p = img.at<cv::Vec3b>(y, x);
      const cv::Vec3b dark(25, 20, 30);
      for (int c = 0; c < 3; ++c) p[c] = static_cast<uchar>(std::lround((1.0 - covered) * p[c] + covered * dark[c]));
    }
  return img;
}

}  // namespace

// The band's height is read to a fraction of a row (the estimator's parting gate
// ramps over a row: counted in whole rows, a parting read either none or full).
TEST(LipFinder, TheDarkBandGrowsByFractionsOfARow) {
  double before = 0.0;
  for (double gap = 6.0; gap <= 8.01; gap += 0.25) {
    SCOPED_TRACE(gap);
    const auto lips = findLips(drawPartedSmoothly(gap), kFace);
    ASSERT_TRUE(lips.has_value());
    if (gap > 6.0) {
      EXPECT_GT(lips->darkRows - before, 0.05);
      EXPECT_LT(lips->darkRows - before, 0.5);
    }
    before = lips->darkRows;
  }
}

TEST(LipFinder, FindsTheSameLipsInAWorkingImage) {
  cv::Mat grey;
  cv::cvtColor(drawFace(true), grey, cv::COLOR_BGR2GRAY);
  facsimile::ImageF image(grey.cols, grey.rows);
  for (int y = 0; y < grey.rows; ++y)
    for (int x = 0; x < grey.cols; ++x) image.at(x, y) = grey.at<uchar>(y, x);
  // The face's quad that anthropometric.h places in kFace, its box found again.
  const FaceRegions regions = anthropometricRegions({double(kFace.x), double(kFace.y), double(kFace.width), double(kFace.height)});
  const FaceBox box = faceBoxOf(regions[RegionId::Face]);
  EXPECT_NEAR(box.x, kFace.x, 0.5);
  EXPECT_NEAR(box.width, kFace.width, 0.5);
  EXPECT_NEAR(box.height, kFace.height, 0.5);
  const auto fromQuad = findLips(image, regions[RegionId::Face]);
  const auto fromBox = findLips(grey, kFace);
  ASSERT_TRUE(fromQuad && fromBox);
  EXPECT_NEAR(fromQuad->left, fromBox->left, 1.0);
  EXPECT_NEAR(fromQuad->right, fromBox->right, 1.0);
  EXPECT_NEAR(fromQuad->darkRows, fromBox->darkRows, 1.0);
}

TEST(LipFinder, TheOutlineHasAPointInEachLipsMiddle) {
  // The AUs measure the corners against both lips' middles and the opening as the
  // lower lip's middle against the upper's (action_units.h): each lip needs one.
  for (const auto& outline : {lipOutline({100, 160, 180, 170, 192}), mouthOutline(130, 180, 60, 20)}) {
    double left = outline[0].x, right = left;
    for (const Point& p : outline) left = std::min(left, p.x), right = std::max(right, p.x);
    int upper = 0, lower = 0;
    const double cx = 0.5 * (left + right), cy = outline[0].y;
    for (const Point& p : outline)
      if (std::abs(p.x - cx) <= (right - left) / 6.0) (p.y < cy ? upper : lower) += 1;
    EXPECT_EQ(upper, 1);
    EXPECT_EQ(lower, 1);
  }
}

// With the mouth open on its teeth the gap is no valley, and a darker line lower
// down (the lower lip's edge over the chin, here a drawn crease) is the strongest
// in the lower face: looked for near where the tracked outline says the lips are,
// the line found is the lips', not the crease.
TEST(LipFinder, LooksForTheLineNearWhereItIsSaidToBe) {
  cv::Mat img = drawFace(true);
  const int crease = kLineY + 22;
  for (int x = kLeft - 5; x <= kRight + 5; ++x)
    for (int y = crease - 1; y <= crease + 1; ++y) {
      cv::Vec3b& p = img.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) p[c] = static_cast<uchar>(std::max(0, p[c] - 110));
    }
  const auto anywhere = findLips(img, kFace);
  ASSERT_TRUE(anywhere.has_value());
  EXPECT_NEAR(anywhere->cornerY, crease, 2.0) << "the strongest line in the lower face";
  const auto near = findLips(img, kFace, kLineY + 2.0);
  ASSERT_TRUE(near.has_value());
  EXPECT_NEAR(near->cornerY, kLineY, 1.5) << "the lips' line, near where they were said to be";
  EXPECT_NEAR(near->left, kLeft, 2.0);
  EXPECT_NEAR(near->right, kRight, 2.0);
}

// Lips pressed together roll in and show less of themselves: the lips' darkness
// round the line (lipRows) narrows with them, while the line's own shadow
// (darkRows) stays as it was.
TEST(LipFinder, ThinnerLipsShowFewerLipRows) {
  const cv::Mat full = drawFace(true), skin = drawFace(false);
  cv::Mat thin = full.clone();
  for (int x = kLeft; x <= kRight; ++x)
    for (int y = kLineY - 7; y <= kLineY + 8; ++y)
      if (std::abs(y - kLineY) >= 4) thin.at<cv::Vec3b>(y, x) = skin.at<cv::Vec3b>(y, x);
  const auto a = findLips(full, kFace), b = findLips(thin, kFace);
  ASSERT_TRUE(a && b);
  EXPECT_GE(a->lipRows - b->lipRows, 2.0) << a->lipRows << " rows of lips, pressed " << b->lipRows;
  EXPECT_NEAR(a->darkRows, b->darkRows, 1.0);
}

// A mouth opened wide shows its dark inside: darkOpening measures it from the tracked
// outline's place, however far below the outline's middle the jaw has taken it, and
// reads a mouth that shows no dark as 0.
TEST(LipFinder, TheDarkOpeningIsAsTallAsTheMouthsInside) {
  // Skin at 150 on a 200x200 working image, an outline 60 px wide and 20 tall round
  // row 100, and a dark inside (30) from row 95 down to `bottom`.
  const auto mouth = [](int bottom) {
    facsimile::ImageF img(200, 200, 1, 150.0f);
    for (int y = 95; y < bottom; ++y)
      for (int x = 75; x < 125; ++x) img.at(x, y) = 30.0f;
    return img;
  };
  const std::vector<Point> outline{{70, 100}, {100, 90}, {130, 100}, {100, 110}};
  for (int bottom : {98, 110, 140, 160}) {
    const auto opening = darkOpening(mouth(bottom), outline);
    ASSERT_TRUE(opening.has_value()) << bottom;
    EXPECT_NEAR(*opening, bottom - 95, 1.0) << "dark rows 95 to " << bottom;
  }
  EXPECT_EQ(darkOpening(facsimile::ImageF(200, 200, 1, 150.0f), outline).value(), 0.0);
  // A mouth at the image's edge, its cheeks off it: nothing to measure against.
  EXPECT_FALSE(darkOpening(mouth(110), {{0, 100}, {30, 90}, {60, 100}, {30, 110}}).has_value());
}
