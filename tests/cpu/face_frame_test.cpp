// The face's own frame (track/face_frame.h, issue 18): the map between the input's
// pixels and the working image round-trips; the working image holds the input's
// picture at the mapped places (a linear ramp, enlarged and reduced); the fits
// mapped back describe the same motion in input pixels; and a frame holds the face
// it was placed round, not one that moved past its margin or changed its size.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "motion/model.h"
#include "track/face_frame.h"

namespace facsimile::track {
namespace {

using motion::Point;
using motion::RegionId;

// Regions of a face whose quad is `height` px tall with its top-left corner at (x, y).
motion::FaceRegions faceAt(double x, double y, double height) {
  const double w = 0.9 * height, k = height / 230.0;
  auto box = [&](double x0, double y0, double x1, double y1) {
    return std::vector<Point>{{x + k * x0, y + k * y0}, {x + k * x1, y + k * y0}, {x + k * x1, y + k * y1},
                              {x + k * x0, y + k * y1}};
  };
  motion::FaceRegions r;
  r[RegionId::Face] = {{x, y}, {x + w, y}, {x + 0.85 * w, y + height}, {x + 0.15 * w, y + height}};
  r[RegionId::EyeRight] = box(30, 50, 90, 80);
  r[RegionId::EyeLeft] = box(117, 50, 177, 80);
  r[RegionId::BrowRight] = box(25, 25, 95, 48);
  r[RegionId::BrowLeft] = box(112, 25, 182, 48);
  r[RegionId::Mouth] = box(60, 160, 147, 205);
  return r;
}

struct Case {
  int width, height;
  double x, y, faceHeight;
};
// A 90-px face in 440×330, the demo's, a 700-px face in 1920×1080, one at the border.
const Case kCases[] = {{440, 330, 170, 120, 90}, {440, 330, 110, 73, 233}, {1920, 1080, 600, 200, 700},
                       {640, 480, -20, 300, 200}};

TEST(FaceFrame, MapRoundTripsAndPutsTheFaceAtItsCanonicalSize) {
  for (const Case& c : kCases) {
    const motion::FaceRegions input = faceAt(c.x, c.y, c.faceHeight);
    const FaceFrame frame = FaceFrame::around(input, c.width, c.height);
    const motion::FaceRegions inFrame = frame.toFace(input);
    EXPECT_NEAR(motion::quadHeight(inFrame[RegionId::Face]), kCanonicalFaceHeight, 0.01 * kCanonicalFaceHeight);
    EXPECT_TRUE(frame.holds(inFrame)) << "a frame holds the face it was placed round";
    const motion::FaceRegions back = frame.toInput(inFrame);
    for (size_t r = 0; r < input.outlines.size(); ++r)
      for (size_t i = 0; i < input.outlines[r].size(); ++i) {
        EXPECT_NEAR(back.outlines[r][i].x, input.outlines[r][i].x, 1e-3);
        EXPECT_NEAR(back.outlines[r][i].y, input.outlines[r][i].y, 1e-3);
      }
    for (double y = -10; y < c.height + 10; y += 37.3)
      for (double x = -10; x < c.width + 10; x += 41.9) {
        const Point p = frame.toInput(frame.toFace(Point{x, y}));
        EXPECT_NEAR(p.x, x, 1e-3);
        EXPECT_NEAR(p.y, y, 1e-3);
      }
  }
}

TEST(FaceFrame, WorkingImageHoldsTheInputAtTheMappedPlaces) {
  for (const Case& c : kCases) {
    // A ramp: both filters (area when reducing, bilinear when enlarging) keep it
    // exact, so the working image must equal it at every mapped pixel centre.
    ImageF gray(c.width, c.height);
    auto ramp = [](double x, double y) { return 20.0 + 0.05 * x + 0.08 * y; };
    for (int y = 0; y < c.height; ++y)
      for (int x = 0; x < c.width; ++x) gray.at(x, y) = static_cast<float>(ramp(x, y));
    const FaceFrame frame = FaceFrame::around(faceAt(c.x, c.y, c.faceHeight), c.width, c.height);
    ImageF work;
    cv::Mat scratch;
    frame.resample(gray, work, scratch);
    ASSERT_EQ(work.width, faceFrameSize().width);
    ASSERT_EQ(work.height, faceFrameSize().height);
    double worst = 0.0;
    for (int y = 2; y < work.height - 2; y += 5)
      for (int x = 2; x < work.width - 2; x += 5) {
        const Point p = frame.toInput(Point{static_cast<double>(x), static_cast<double>(y)});
        // Past the input's edge the edge is repeated: only the inside is a ramp.
        if (p.x < 1 || p.y < 1 || p.x > c.width - 2 || p.y > c.height - 2) continue;
        worst = std::max(worst, std::abs(work.at(x, y) - ramp(p.x, p.y)));
      }
    EXPECT_LT(worst, 0.02) << c.width << "x" << c.height << ", a " << c.faceHeight << "-px face";
  }
}

TEST(FaceFrame, FitsMappedBackDescribeTheSameMotionInInputPixels) {
  const Case c = kCases[2];
  const FaceFrame frame = FaceFrame::around(faceAt(c.x, c.y, c.faceHeight), c.width, c.height);
  motion::RegionFits fits;
  const motion::ModelKind kinds[] = {motion::ModelKind::Planar, motion::ModelKind::Affine,
                                     motion::ModelKind::AffineCurvature};
  for (size_t r = 0; r < fits.fits.size(); ++r) {
    motion::MotionParams& p = fits.fits[r].params;
    p.a = {0.7, 0.01, -0.02, -0.4, 0.015, 0.005};
    p.p0 = 2e-5, p.p1 = -3e-5, p.c = 4e-4;
    fits.centres[r] = {120.0 + r, 140.0 - r};
  }
  const motion::RegionFits back = frame.toInput(fits);
  for (size_t r = 0; r < fits.fits.size(); ++r)
    for (const motion::ModelKind kind : kinds)
      for (double dy : {-40.0, 0.0, 25.0})
        for (double dx : {-50.0, 10.0, 35.0}) {
          // A point in the face frame and the same point in the input.
          const Point q{fits.centres[r].x + dx, fits.centres[r].y + dy};
          const Point p = frame.toInput(q);
          const motion::Flow2 inFace = motion::modelFlow(kind, fits.fits[r].params, dx, dy);
          const motion::Flow2 inInput = motion::modelFlow(kind, back.fits[r].params, p.x - back.centres[r].x,
                                                          p.y - back.centres[r].y);
          EXPECT_NEAR(inInput.u, inFace.u / frame.scaleX(), 1e-9);
          EXPECT_NEAR(inInput.v, inFace.v / frame.scaleY(), 1e-9);
        }
}

TEST(FaceFrame, ItHoldsUntilTheFaceLeavesItsMarginOrChangesItsSize) {
  const motion::FaceRegions input = faceAt(600, 200, 700);
  const FaceFrame frame = FaceFrame::around(input, 1920, 1080);
  auto moved = [&](double dx, double dy, double scale) {
    motion::FaceRegions r = frame.toFace(input);
    const Point centre{faceFrameSize().width / 2.0, faceFrameSize().height / 2.0};
    for (auto& outline : r.outlines)
      for (Point& p : outline) p = {centre.x + (p.x - centre.x) * scale + dx, centre.y + (p.y - centre.y) * scale + dy};
    return r;
  };
  EXPECT_TRUE(frame.holds(moved(0.1 * kCanonicalFaceHeight, 0, 1.0)));
  EXPECT_FALSE(frame.holds(moved(0.3 * kCanonicalFaceHeight, 0, 1.0)));
  EXPECT_FALSE(frame.holds(moved(0, -0.3 * kCanonicalFaceHeight, 1.0)));
  EXPECT_TRUE(frame.holds(moved(0, 0, 1.1)));
  EXPECT_FALSE(frame.holds(moved(0, 0, 1.0 / 1.3)));
}

}  // namespace
}  // namespace facsimile::track
