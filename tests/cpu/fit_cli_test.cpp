// `facsimile fit PHOTO [--points F.pts] -o face.glb` run as a child process
// (tests/cli/cli_support.h): a fit from a .pts and one from the cascades, each .glb
// read back; and the refusals — missing photo, non-image photo, a .pts with 67
// points or a malformed line, no face, a bad output name, an unwritable output —
// each one stderr line, exit 1, and no file or temporary left behind.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "cli/cli_support.h"
#include "cpu/fit_test_face.h"
#include "export/gltf_read.h"
#include "face/action_units.h"
#include "face/generic_face.h"
#include "fit/photo_fit.h"

namespace facsimile::cli {
namespace {

using namespace facsimile::testing::cli;

// The generic face's 39 points under a similarity into a 400×360 photo, as 68 points.
std::string ptsFor(const face::FaceMesh& generic, int points = 68) {
  std::array<glm::vec2, face::kFittingPointCount> p{};
  for (int i = 0; i < face::kFittingPointCount; ++i) {
    const glm::vec3& q = generic.positions[generic.features[i].vertex];
    p[i] = {200.0f + 110.0f * q.x, 170.0f - 110.0f * q.y};
  }
  const auto ibug = facsimile::testing::ibugFromFitting(p);
  std::ostringstream s;
  s << "version: 1\nn_points: " << points << "\n{\n";
  for (int i = 0; i < points; ++i) s << ibug[i % 68].x << " " << ibug[i % 68].y << "\n";
  s << "}\n";
  return s.str();
}

void writePhoto(const Scratch& scratch, const std::string& name) { writePng(scratch.path(name), texture(400, 360, 5)); }

TEST(FitCli, FitsAPhotoWithItsPointsAndWritesAGlb) {
  Scratch scratch("facsimile-fit");
  writePhoto(scratch, "me.png");
  const face::FaceMesh generic = face::buildGenericFace();
  writeBytes(scratch.path("me.pts"), ptsFor(generic));
  const Result r = scratch.run({"fit", "me.png", "--points", "me.pts", "-o", "me.glb"});
  ASSERT_TRUE(succeeded(r)) << r;
  EXPECT_EQ(scratch.files(), (std::set<std::string>{"me.png", "me.pts", "me.glb"}));
  const gltf::GlbFace face = gltf::readGlb(scratch.path("me.glb").string());
  EXPECT_EQ(face.mesh.vertexCount(), generic.vertexCount());
  EXPECT_EQ(face.texture.width, 400);
  EXPECT_EQ(face.texture.height, 360);
  EXPECT_EQ(face.targets.size(), face.weights.size());
  // One morph target per Action Unit target of the basis, by the basis's names.
  const face::AuBasis& basis = face::genericAuBasis();
  ASSERT_EQ(face.targets.size(), basis.targets.size());
  for (size_t i = 0; i < basis.targets.size(); ++i) EXPECT_EQ(face.targets[i].name, basis.targets[i].name);
  // The points land where the .pts put them (uv × photo size, half a pixel in).
  const glm::vec2 uv = face.mesh.uvs[face.mesh.vertex("nose_tip")];
  const glm::vec3& tip = generic.point("nose_tip");
  EXPECT_NEAR(uv.x * 400 - 0.5f, 200.0f + 110.0f * tip.x, 0.05f);
  EXPECT_NEAR(uv.y * 360 - 0.5f, 170.0f - 110.0f * tip.y, 0.05f);
}

TEST(FitCli, FitsAPhotoFromTheCascades) {
  Scratch scratch("facsimile-fit");
  cv::VideoCapture video(opencvData("Megamind.avi", "video"));
  video.set(cv::CAP_PROP_POS_FRAMES, 10);  // a frame where the cascades find the face
  cv::Mat frame;
  ASSERT_TRUE(video.read(frame));
  ASSERT_TRUE(cv::imwrite(scratch.path("megamind.png").string(), frame));
  const Result r = scratch.run({"fit", "megamind.png", "-o", "megamind.glb"});
  ASSERT_TRUE(succeeded(r)) << r;
  const gltf::GlbFace face = gltf::readGlb(scratch.path("megamind.glb").string());
  EXPECT_EQ(face.texture.width, frame.cols);
}

// A photo of a scene rather than a portrait (opencv-doc's messi5.jpg: a player among
// a crowd) is refused, not fitted and textured with shirt and crowd (issue 21).
TEST(FitCli, RefusesAPhotoThatIsNoPortrait) {
  Scratch scratch("facsimile-fit");
  const std::string scene = std::string(FACSIMILE_TEST_IMAGES) + "/messi5.jpg";
  ASSERT_TRUE(fs::exists(scene)) << scene << " is missing: scripts/setup.sh installs opencv-doc";
  expectRefusal(scratch, {"fit", scene, "-o", "out.glb"}, kBadInput, {"messi5.jpg", "--points F.pts"});
}

TEST(FitCli, Refusals) {
  Scratch scratch("facsimile-fit");
  writePhoto(scratch, "me.png");
  const face::FaceMesh generic = face::buildGenericFace();
  writeBytes(scratch.path("me.pts"), ptsFor(generic));
  writeBytes(scratch.path("short.pts"), ptsFor(generic, 67));
  std::string bad = ptsFor(generic);
  bad.replace(bad.find('\n', bad.find("{\n") + 2) + 1, 0, "12.5 twelve\n");  // a bad line 5
  writeBytes(scratch.path("bad.pts"), bad);
  writeBytes(scratch.path("notes.png"), "these are notes, not a picture\n");
  writePng(scratch.path("wall.png"), cv::Mat(240, 320, CV_8UC1, cv::Scalar(128)));

  expectRefusal(scratch, {"fit", "none.jpg", "--points", "me.pts", "-o", "out.glb"}, kBadInput, {"none.jpg", "no such file"});
  expectRefusal(scratch, {"fit", "notes.png", "--points", "me.pts", "-o", "out.glb"}, kBadInput, {"notes.png", "not an image"});
  expectRefusal(scratch, {"fit", "me.png", "--points", "short.pts", "-o", "out.glb"}, kBadInput, {"short.pts", "67", "68"});
  expectRefusal(scratch, {"fit", "me.png", "--points", "bad.pts", "-o", "out.glb"}, kBadInput, {"bad.pts", "line 5", "twelve"});
  expectRefusal(scratch, {"fit", "me.png", "--points", "none.pts", "-o", "out.glb"}, kBadInput, {"none.pts", "no such file"});
  expectRefusal(scratch, {"fit", "wall.png", "-o", "out.glb"}, kBadInput, {"wall.png", "no face found", "--points"});
  expectRefusal(scratch, {"fit", "me.png", "--points", "me.pts", "-o", "out.gltf"}, kBadInput, {"out.gltf", ".glb"});
  expectRefusal(scratch, {"fit", "me.png", "--points", "me.pts", "-o", "no-such-folder/out.glb"}, kBadInput,
                {"no-such-folder/out.glb", "could not be written"});
  expectRefusal(scratch, {"fit", "me.png", "--points", "me.pts"}, 2, {"-o"});
}

}  // namespace
}  // namespace facsimile::cli
