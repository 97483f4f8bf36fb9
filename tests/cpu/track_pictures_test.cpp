// What `track` shows of an HD input at a bounded size (issue 18), without a GPU:
//  - overlay.mp4's size: the input's up to kMaxOverlayHeight rows, reduced above it
//    with the aspect kept and an even width;
//  - the reduced overlay: the picture where the input's lies at that size, and the
//    regions drawn where they lie on it (a 1080p input's outline at 2/3 of its pixels);
//  - side_by_side's row of a 1080p input: panels kMaxPanelHeight tall, the regions on
//    the middle one at the panel's scale;
//  - the photo the 3D face is fitted to: the face's part of the frame, at most
//    kMaxPhotoSide on its longer side, the fitting points moved onto the same places.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <set>
#include <utility>

#include "motion/action_units.h"
#include "track/au_plot.h"
#include "track/face_photo.h"
#include "track/region_overlay.h"
#include "track/side_by_side.h"

namespace facsimile::track {
namespace {

using motion::RegionId;

// A quad face region with its corners at `x0..x1, y0..y1`; the other regions empty.
motion::FaceRegions faceQuad(double x0, double y0, double x1, double y1) {
  motion::FaceRegions regions;
  regions[RegionId::Face] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  return regions;
}

bool isFaceGreen(const cv::Vec3b& p) { return p[1] > 150 && p[0] < 130 && p[2] < 130; }

TEST(TrackPictures, OverlayIsTheInputsSizeUpToHdAndReducedAboveIt) {
  EXPECT_EQ(reducedSize({440, 330}, kMaxOverlayHeight), cv::Size(440, 330));
  EXPECT_EQ(reducedSize({1280, 720}, kMaxOverlayHeight), cv::Size(1280, 720));
  EXPECT_EQ(reducedSize({1920, 1080}, kMaxOverlayHeight), cv::Size(1280, 720));
  EXPECT_EQ(reducedSize({3840, 2160}, kMaxOverlayHeight), cv::Size(1280, 720));
  const cv::Size odd = reducedSize({1001, 1000}, kMaxOverlayHeight);
  EXPECT_EQ(odd.height, kMaxOverlayHeight);
  EXPECT_EQ(odd.width % 2, 0);
  EXPECT_NEAR(odd.width, 1001.0 * 720 / 1000, 1.0);
}

TEST(TrackPictures, ReducedOverlayDrawsTheRegionsWhereTheyLieAtItsSize) {
  cv::Mat input(1080, 1920, CV_8UC3, cv::Scalar(40, 40, 40));
  cv::rectangle(input, cv::Rect(1500, 600, 60, 60), cv::Scalar(250, 250, 250), cv::FILLED);  // a bright square
  const motion::FaceRegions regions = faceQuad(600.5, 300.5, 1200.5, 900.5);
  cv::Mat out(reducedSize(input.size(), kMaxOverlayHeight), CV_8UC3), scratch;
  drawReducedOverlay(input, &regions, 7, out, scratch);
  ASSERT_EQ(out.size(), cv::Size(1280, 720));
  // The square at 2/3 of its place and size: (1000..1040, 400..440).
  EXPECT_GT(out.at<cv::Vec3b>(420, 1020)[0], 200);
  EXPECT_LT(out.at<cv::Vec3b>(420, 960)[0], 80);
  // The quad's left edge, x = (600.5 + 0.5) * 2/3 - 0.5 = 400.2, half-way down.
  int green = -1;
  for (int x = 380; x <= 420; ++x)
    if (isFaceGreen(out.at<cv::Vec3b>(400, x))) {
      green = x;
      break;
    }
  EXPECT_NEAR(green, 400, 1) << "the face quad's left edge at the reduced size";
  // A picture of the input's own size is the plain overlay.
  cv::Mat same(input.size(), CV_8UC3), plain;
  drawReducedOverlay(input, &regions, 7, same, scratch);
  drawRegionOverlay(input, &regions, 7, plain);
  EXPECT_EQ(cv::norm(same, plain, cv::NORM_INF), 0.0);
}

TEST(TrackPictures, TheLandmarksAreDottedWhereTheyLieAtEachSize) {
  cv::Mat input(1080, 1920, CV_8UC3, cv::Scalar(40, 40, 40));
  motion::Landmarks points{};
  for (size_t i = 0; i < points.size(); ++i) points[i] = {600.5 + 9.0 * static_cast<double>(i), 450.5};
  cv::Mat plain;
  drawRegionOverlay(input, nullptr, 1, plain, &points);
  EXPECT_GT(plain.at<cv::Vec3b>(450, 600 + 9 * 30)[0], 200) << "landmark 30 at its pixel";
  EXPECT_LT(plain.at<cv::Vec3b>(450, 604 + 9 * 30)[0], 80) << "between two landmarks";
  // Reduced to 720 rows: at 2/3 of their places.
  cv::Mat out(reducedSize(input.size(), kMaxOverlayHeight), CV_8UC3), scratch;
  drawReducedOverlay(input, nullptr, 1, out, scratch, &points);
  const int x = static_cast<int>(std::lround((600.5 + 9.0 * 30 + 0.5) * 2.0 / 3.0 - 0.5));
  EXPECT_GT(out.at<cv::Vec3b>(300, x)[0], 150) << "landmark 30 at the reduced size";
  // And side_by_side's middle panel has them too.
  const cv::Mat face(480, 480, CV_8UC3, cv::Scalar(10, 10, 200));
  cv::Mat row, without;
  composeSideBySide(input, nullptr, 1, face, row, scratch, &points);
  composeSideBySide(input, nullptr, 1, face, without, scratch);
  EXPECT_GT(cv::norm(row, without, cv::NORM_INF), 100.0);
}

TEST(TrackPictures, SideBySideOfHdInputHasPanelsAtTheirHeight) {
  cv::Mat input(1080, 1920, CV_8UC3, cv::Scalar(40, 40, 40));
  const cv::Mat face(480, 480, CV_8UC3, cv::Scalar(10, 10, 200));
  const motion::FaceRegions regions = faceQuad(600.5, 300.5, 1200.5, 900.5);
  cv::Mat row, scratch;
  composeSideBySide(input, &regions, 3, face, row, scratch);
  const cv::Size panel = reducedSize(input.size(), kMaxPanelHeight);
  ASSERT_EQ(panel.height, kMaxPanelHeight);
  EXPECT_EQ(row.size(), sideBySideSize(input.size(), face.size()));
  EXPECT_EQ(row.size(), cv::Size(2 * panel.width + 480, kMaxPanelHeight));
  // The quad's left edge in the middle panel: x = 601 * panel/1080 - 0.5.
  const double edge = 601.0 * panel.height / 1080.0 - 0.5;
  int green = -1;
  for (int x = panel.width + static_cast<int>(edge) - 10; x <= panel.width + static_cast<int>(edge) + 10; ++x)
    if (isFaceGreen(row.at<cv::Vec3b>(240, x))) {
      green = x - panel.width;
      break;
    }
  EXPECT_NEAR(green, edge, 1.0);
  EXPECT_FALSE(isFaceGreen(row.at<cv::Vec3b>(240, static_cast<int>(edge))))
      << "no outline on the left panel (the input as it is)";
  EXPECT_EQ(row.at<cv::Vec3b>(240, row.cols - 10), cv::Vec3b(10, 10, 200)) << "the face on the right";
}

TEST(TrackPictures, FacePhotoIsTheFacesPartAtABoundedSizeWithThePointsOnIt) {
  cv::Mat frame(1080, 1920, CV_8UC3, cv::Scalar(30, 30, 30));
  fit::FittingPoints points;
  // Points spread over a 900-px face, centred at (960, 540).
  for (size_t i = 0; i < points.size(); ++i) {
    const double a = 6.2831853 * static_cast<double>(i) / points.size();
    points[i] = {static_cast<float>(960 + 450 * std::cos(a)), static_cast<float>(540 + 450 * std::sin(a))};
  }
  // A mark under point 5: it must be under the moved point 5 in the photo.
  const cv::Point mark(cvRound(points[5].x), cvRound(points[5].y));
  cv::circle(frame, mark, 12, cv::Scalar(255, 255, 255), cv::FILLED);
  fit::FittingPoints moved = points;
  const cv::Mat photo = facePhoto(frame, moved);
  EXPECT_LE(std::max(photo.cols, photo.rows), kMaxPhotoSide);
  EXPECT_GE(std::max(photo.cols, photo.rows), kMaxPhotoSide - 1);
  const cv::Vec3b under = photo.at<cv::Vec3b>(cvRound(moved[5].y), cvRound(moved[5].x));
  EXPECT_GT(under[0], 200) << "point 5 moved onto its mark";
  // A small face keeps the frame's own pixels: cut, not reduced.
  fit::FittingPoints small;
  for (size_t i = 0; i < small.size(); ++i) small[i] = {100.0f + static_cast<float>(i), 100.0f + static_cast<float>(i % 7)};
  fit::FittingPoints smallMoved = small;
  const cv::Mat cut = facePhoto(frame, smallMoved);
  EXPECT_LT(cut.cols, 200);
  EXPECT_NEAR(smallMoved[3].x - smallMoved[0].x, small[3].x - small[0].x, 1e-4) << "the frame's own scale";
}

}  // namespace
}  // namespace facsimile::track

// aus.png: every curve its own look, for more curves than aus.csv has AU columns
// (issue 21: ten colours repeated, and three pairs of Megamind's AUs shared one).
TEST(TrackPictures, EveryAuCurveHasALookOfItsOwn) {
  std::set<std::pair<int, int>> looks;
  for (int k = 0; k < facsimile::track::kStyles; ++k) {
    const facsimile::track::CurveStyle s = facsimile::track::curveStyle(k);
    looks.insert({s.colour, s.pattern});
  }
  EXPECT_EQ(looks.size(), static_cast<size_t>(facsimile::track::kStyles));
  EXPECT_GE(facsimile::track::kStyles, static_cast<int>(facsimile::motion::actionUnitNames().size()));
}
