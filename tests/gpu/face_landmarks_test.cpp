// The 68 landmarks (motion/face_landmarks.h) on the project's own render of the
// generic face: each eye's points in that eye's quad (the subject's left, points
// 42-47, in the image's right one), the mouth's on the mouth, from the face quad's
// square as the tracker starts them; and the model missing named with its package.
#include <gtest/gtest.h>

#include "core/error.h"
#include "fit/face_source.h"
#include "motion/face_landmarks.h"
#include "support/gpu_test.h"
#include "synth/sequence_renderer.h"


namespace facsimile {
using motion::Point;
using motion::RegionId;

namespace {

Point centreOf(const motion::Landmarks& p, int from, int to) {
  Point m{0.0, 0.0};
  for (int i = from; i < to; ++i) m.x += p[i].x, m.y += p[i].y;
  return {m.x / (to - from), m.y / (to - from)};
}

// Whether `p` lies in `outline`'s box grown by `grow` of its height on every side.
bool near(const Point& p, const std::vector<Point>& outline, double grow) {
  const motion::Bounds b = motion::boundsOf(outline);
  const double g = grow * b.height();
  return p.x >= b.minX - g && p.x <= b.maxX + g && p.y >= b.minY - g && p.y <= b.maxY + g;
}

}  // namespace

class FaceLandmarks : public testing::GpuTest {};

TEST_F(FaceLandmarks, FallOnTheRenderedFacesFeatures) {
  const fit::FaceAssets face = fit::loadFace(fit::FaceSource{});
  synth::SequenceRenderer renderer(testing::gpuContext(), face.mesh, face.basis, face.texture, 440, 330);
  const ImageF image = renderer.render({});
  const motion::FaceRegions regions = renderer.neutralRegions();
  const motion::LandmarkDetector detector;
  const motion::Landmarks points = detector.locateFromRough(image, motion::squareOfQuad(regions[RegionId::Face]));
  EXPECT_TRUE(near(centreOf(points, 42, 48), regions[RegionId::EyeLeft], 0.5));
  EXPECT_TRUE(near(centreOf(points, 36, 42), regions[RegionId::EyeRight], 0.5));
  EXPECT_TRUE(near(centreOf(points, 48, 68), regions[RegionId::Mouth], 0.25));
  for (int e = 0; e < 2; ++e) {
    EXPECT_GT(motion::eyeAspect(points, e), 0.1) << "eye " << e << " open";
    EXPECT_LT(motion::eyeAspect(points, e), 0.6) << "eye " << e;
  }
  // The square round them is the face's: on the quad's centre, about its size.
  const motion::FaceSquare quad = motion::squareOfQuad(regions[RegionId::Face]);
  const motion::FaceSquare square = motion::squareAround(points);
  EXPECT_GT(square.side, 0.5 * quad.side);
  EXPECT_LT(square.side, 2.0 * quad.side);
  EXPECT_LT(std::hypot(square.centre.x - quad.centre.x, square.centre.y - quad.centre.y), 0.5 * quad.side);
}

TEST_F(FaceLandmarks, AMissingModelIsNamedWithItsPackage) {
  try {
    const motion::LandmarkDetector detector("/nonexistent/shape_predictor.dat");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/shape_predictor.dat"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("libdlib-data"), std::string::npos) << e.what();
  }
}
}  // namespace facsimile
