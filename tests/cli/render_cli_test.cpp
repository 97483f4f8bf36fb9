// `facsimile render` run as a child process (tests/cli/cli_support.h): pictures of
// the generic face, of a fitted .glb and of a photo fitted on the spot, with AUs
// and expressions; and the refusals — a size of zero or beyond the device, an
// unknown AU or expression, an intensity out of range, a bad mode or angle,
// unreadable faces and photos, an output OpenCV cannot write or no folder to hold it — each one stderr line, exit 1
// (2 for a command line that does not parse), and no file left behind.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "cli/cli_support.h"
#include "cpu/fit_test_face.h"
#include "face/feature_points.h"
#include "face/generic_face.h"

namespace facsimile::cli {
namespace {

using namespace facsimile::testing::cli;

cv::Mat readPicture(const Scratch& scratch, const std::string& name) {
  cv::Mat image = cv::imread(scratch.path(name).string(), cv::IMREAD_COLOR);
  EXPECT_FALSE(image.empty()) << name;
  return image;
}

double meanAbsDifference(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  const cv::Scalar m = cv::mean(diff);
  return (m[0] + m[1] + m[2]) / 3.0;
}

// A 68-point .pts for a photo in which the generic face sits at 110 px per face unit.
std::string ptsForGeneric() {
  const face::FaceMesh& generic = face::genericFace();
  std::array<glm::vec2, face::kFittingPointCount> p{};
  for (int i = 0; i < face::kFittingPointCount; ++i) {
    const glm::vec3& q = generic.positions[generic.features[i].vertex];
    p[i] = {200.0f + 110.0f * q.x, 170.0f - 110.0f * q.y};
  }
  std::ostringstream s;
  s << "version: 1\nn_points: 68\n{\n";
  for (const glm::vec2& q : facsimile::testing::ibugFromFitting(p)) s << q.x << " " << q.y << "\n";
  s << "}\n";
  return s.str();
}

TEST(RenderCli, RendersTheGenericFaceInEachModeAndSize) {
  Scratch scratch("facsimile-render");
  ASSERT_TRUE(succeeded(scratch.run({"render", "-o", "face.png"})));
  const cv::Mat textured = readPicture(scratch, "face.png");
  EXPECT_EQ(textured.cols, 512);
  EXPECT_EQ(textured.rows, 512);
  const Result wire = scratch.run({"render", "--mode", "wire", "--size", "320x200", "-o", "wire.png"});
  ASSERT_TRUE(succeeded(wire)) << wire;
  const cv::Mat lines = readPicture(scratch, "wire.png");
  EXPECT_EQ(lines.cols, 320);
  EXPECT_EQ(lines.rows, 200);
  cv::Scalar mean, stddev;
  cv::meanStdDev(lines, mean, stddev);
  EXPECT_GT(stddev[0], 10.0) << "a wireframe has lines on its background";
}

TEST(RenderCli, ExpressionsAndAusChangeThePictureAndScalesAgree) {
  Scratch scratch("facsimile-render");
  ASSERT_TRUE(succeeded(scratch.run({"render", "--mode", "flat", "-o", "neutral.png"})));
  ASSERT_TRUE(succeeded(scratch.run({"render", "--mode", "flat", "--expression", "surprise", "-o", "surprise.png"})));
  ASSERT_TRUE(succeeded(scratch.run({"render", "--mode", "flat", "--aus", "AU12=0.8", "-o", "unit.png"})));
  ASSERT_TRUE(
      succeeded(scratch.run({"render", "--mode", "flat", "--aus", "AU12=4", "--scale", "openface", "-o", "openface.png"})));
  ASSERT_TRUE(succeeded(scratch.run({"render", "--mode", "flat", "--yaw", "30", "-o", "turned.png"})));
  const cv::Mat neutral = readPicture(scratch, "neutral.png");
  EXPECT_GT(meanAbsDifference(neutral, readPicture(scratch, "surprise.png")), 0.5);
  EXPECT_GT(meanAbsDifference(neutral, readPicture(scratch, "unit.png")), 0.1);
  EXPECT_GT(meanAbsDifference(neutral, readPicture(scratch, "turned.png")), 2.0);
  // 4 on OpenFace's 0-5 scale is 0.8 on ours: the same picture.
  EXPECT_EQ(meanAbsDifference(readPicture(scratch, "unit.png"), readPicture(scratch, "openface.png")), 0.0);
}

TEST(RenderCli, RendersAFittedGlbAndAPhotoFittedOnTheSpot) {
  Scratch scratch("facsimile-render");
  writePng(scratch.path("me.png"), texture(400, 360, 9));
  writeBytes(scratch.path("me.pts"), ptsForGeneric());
  const Result fit = scratch.run({"fit", "me.png", "--points", "me.pts", "-o", "me.glb"});
  ASSERT_TRUE(succeeded(fit)) << fit;
  const Result fromGlb = scratch.run({"render", "--face", "me.glb", "--expression", "happiness", "-o", "glb.png"});
  ASSERT_TRUE(succeeded(fromGlb)) << fromGlb;
  const Result fromPhoto =
      scratch.run({"render", "--photo", "me.png", "--points", "me.pts", "--expression", "happiness", "-o", "photo.png"});
  ASSERT_TRUE(succeeded(fromPhoto)) << fromPhoto;
  // The same fit, through the file or on the spot: the same picture.
  EXPECT_LT(meanAbsDifference(readPicture(scratch, "glb.png"), readPicture(scratch, "photo.png")), 0.05);
}

TEST(RenderCli, Refusals) {
  Scratch scratch("facsimile-render");
  writeBytes(scratch.path("notes.glb"), "not a glTF file\n");
  writeBytes(scratch.path("notes.png"), "these are notes, not a picture\n");
  expectRefusal(scratch, {"render", "--size", "0x0", "-o", "out.png"}, kBadInput, {"0x0"});
  expectRefusal(scratch, {"render", "--size", "100000x100000", "-o", "out.png"}, kBadInput, {"100000"});
  expectRefusal(scratch, {"render", "--aus", "AU99=0.5", "-o", "out.png"}, kBadInput, {"AU99"});
  expectRefusal(scratch, {"render", "--aus", "AU12=1.5", "-o", "out.png"}, kBadInput, {"AU12", "1.5"});
  expectRefusal(scratch, {"render", "--aus", "AU12=6", "--scale", "openface", "-o", "out.png"}, kBadInput, {"AU12"});
  expectRefusal(scratch, {"render", "--aus", "AU12=much", "-o", "out.png"}, kBadInput, {"much"});
  expectRefusal(scratch, {"render", "--expression", "joy", "-o", "out.png"}, kBadInput, {"joy", "happiness"});
  expectRefusal(scratch, {"render", "--mode", "sketch", "-o", "out.png"}, kBadInput, {"sketch"});
  expectRefusal(scratch, {"render", "--scale", "percent", "-o", "out.png"}, kBadInput, {"percent"});
  expectRefusal(scratch, {"render", "--face", "none.glb", "-o", "out.png"}, kBadInput, {"none.glb"});
  expectRefusal(scratch, {"render", "--face", "notes.glb", "-o", "out.png"}, kBadInput, {"notes.glb"});
  expectRefusal(scratch, {"render", "--photo", "none.png", "-o", "out.png"}, kBadInput, {"none.png"});
  expectRefusal(scratch, {"render", "--photo", "notes.png", "-o", "out.png"}, kBadInput, {"notes.png"});
  expectRefusal(scratch, {"render", "-o", "out.unknown"}, kBadInput, {"out.unknown"});
  expectRefusal(scratch, {"render", "-o", "no-such-folder/out.png"}, kBadInput, {"no-such-folder/out.png", "could not be written"});
  expectRefusal(scratch, {"render", "--yaw", "nan", "-o", "out.png"}, kBadInput, {"--yaw"});
  expectRefusal(scratch, {"render", "--points", "me.pts", "-o", "out.png"}, 2, {"--points"});
  expectRefusal(scratch, {"render", "--face", "notes.glb", "--photo", "notes.png", "-o", "out.png"}, 2, {"--face"});
  expectRefusal(scratch, {"render"}, 2, {"-o"});
}

}  // namespace
}  // namespace facsimile::cli
