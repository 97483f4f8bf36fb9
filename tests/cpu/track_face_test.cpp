// The parts of `track`'s 3D face that need no GPU (issue 5):
//  - the head pose read off the tracked face quad (track/head_pose_from_face.h): a
//    face-sized quad on the 3D face turned by face::applyHeadPose — the engine's own
//    head movements — and seen through a pinhole camera reads back as that turn
//    (sign and size), while moving closer or sideways reads as no turn at all;
//  - its quaternion (what animation.glb carries) rotates as applyHeadPose does;
//  - animation.glb's head node and rotation channel (engine/export/gltf_export.h),
//    re-read with tinygltf: keyframes, targets, the rotation per frame, and the
//    node hierarchy putting the rotation about the neck pivot;
//  - the 39 fitting points placed from the tracked regions
//    (track/fit_points_from_regions.h).
#include <gtest/gtest.h>

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <unistd.h>
#include <string>
#include <vector>

#include "track/fit_points_from_regions.h"
#include "track/head_pose_from_face.h"
#include "core/error.h"
#include "export/gltf_export.h"
#include "export/gltf_read.h"
#include "face/action_units.h"
#include "face/generic_face.h"

namespace facsimile::track {
namespace {

// A pinhole camera on +z looking at the face (x right = the subject's left, y up in
// face units, image y down), as the renderer's front view.
struct Pinhole {
  double focal = 600.0, distance = 6.0, cx = 220.0, cy = 165.0;
  glm::dvec3 shift{0.0};  // the head moved (face units)
  [[nodiscard]] motion::Point project(const glm::vec3& p) const {
    const glm::dvec3 q = glm::dvec3(p) + shift;
    const double depth = distance - q.z;
    return {cx + focal * q.x / depth, cy - focal * q.y / depth};
  }
};

// The tracked face quad: temples at the brows' height down to the jaw, on the face's
// front (top-left, top-right, bottom-right, bottom-left in the image).
std::vector<glm::vec3> faceQuad3d() {
  const face::FaceMesh& m = face::genericFace();
  const glm::vec3 r = m.point("contour_00"), l = m.point("contour_11");
  const glm::vec3 jr = m.point("contour_03"), jl = m.point("contour_08");
  const float front = m.point("nose_bridge").z - 0.25f;
  const float top = m.point("brow_left_middle").y + 0.1f;
  return {{r.x, top, front}, {l.x, top, front}, {jl.x, jl.y, front}, {jr.x, jr.y, front}};
}

std::vector<motion::Point> seen(const Pinhole& camera, const face::HeadPose& pose) {
  std::vector<motion::Point> out;
  for (const glm::vec3& p : faceQuad3d()) out.push_back(camera.project(face::applyHeadPose(pose, p)));
  return out;
}

constexpr float kDegree = 0.017453292f;

TEST(TrackHeadPose, ReadsEachTurnWithItsSignAndSize) {
  const Pinhole camera;
  const auto first = seen(camera, {});
  struct Case {
    const char* name;
    face::HeadPose pose;
  };
  for (float degrees : {-20.0f, -8.0f, 8.0f, 20.0f}) {
    const float a = degrees * kDegree;
    for (const Case& c : {Case{"yaw", {a, 0, 0}}, Case{"pitch", {0, a, 0}}, Case{"roll", {0, 0, a}}}) {
      SCOPED_TRACE(std::string(c.name) + " " + std::to_string(degrees) + " degrees");
      const face::HeadPose read = headPoseFromFaceQuad(first, seen(camera, c.pose), camera.focal);
      // Roll is read exactly from the edges' direction; yaw and pitch from the
      // perspective of a flat quad turning about a pivot behind it: within a fifth
      // of the turn plus a degree, and never with the wrong sign.
      const float tolerance = 0.2f * std::abs(a) + kDegree;
      EXPECT_NEAR(read.yaw, c.pose.yaw, tolerance);
      EXPECT_NEAR(read.pitch, c.pose.pitch, tolerance);
      EXPECT_NEAR(read.roll, c.pose.roll, c.pose.roll != 0 ? 0.05f * std::abs(a) + 0.2f * kDegree : tolerance);
    }
  }
}

TEST(TrackHeadPose, MovingCloserOrSidewaysIsNoTurn) {
  const Pinhole camera;
  const auto first = seen(camera, {});
  Pinhole moved = camera;
  moved.shift = {0.8, -0.3, 1.5};  // sideways, down and a quarter closer
  const face::HeadPose read = headPoseFromFaceQuad(first, seen(moved, {}), camera.focal);
  EXPECT_NEAR(read.yaw, 0.0f, 0.5f * kDegree);
  EXPECT_NEAR(read.pitch, 0.0f, 0.5f * kDegree);
  EXPECT_NEAR(read.roll, 0.0f, 0.5f * kDegree);
}

TEST(TrackHeadPose, DegenerateQuadsReadAsNoTurn) {
  const std::vector<motion::Point> quad{{10, 10}, {50, 10}, {50, 60}, {10, 60}};
  const std::vector<motion::Point> collapsed{{10, 10}, {10.2, 10}, {10.2, 60}, {10, 60}};
  for (const auto& [a, b] : {std::pair{quad, collapsed}, std::pair{collapsed, quad}, std::pair{quad, std::vector<motion::Point>{}}}) {
    const face::HeadPose read = headPoseFromFaceQuad(a, b, 400.0);
    EXPECT_EQ(read.yaw, 0.0f);
    EXPECT_EQ(read.pitch, 0.0f);
    EXPECT_EQ(read.roll, 0.0f);
  }
}

TEST(TrackHeadPose, PoseBecomesHeadAusOnTheirScale) {
  face::AuIntensities aus;
  setHeadAus({15.0f * kDegree, -45.0f * kDegree, 0.0f}, aus);
  EXPECT_NEAR(aus.at("AU51"), 0.5f, 1e-5f);  // 15° of the 30° at 1
  EXPECT_EQ(aus.at("AU52"), 0.0f);
  EXPECT_EQ(aus.at("AU53"), 0.0f);
  EXPECT_EQ(aus.at("AU54"), 1.0f);  // 45° down, clamped at 1
  EXPECT_EQ(aus.at("AU55"), 0.0f);
  EXPECT_EQ(aus.at("AU56"), 0.0f);
  // And back through the face's own reading of them.
  const face::HeadPose back = face::headPose(aus);
  EXPECT_NEAR(back.yaw, 15.0f * kDegree, 1e-5f);
  EXPECT_NEAR(back.pitch, -30.0f * kDegree, 1e-5f);
}

TEST(TrackHeadPose, QuaternionRotatesAsApplyHeadPose) {
  for (const face::HeadPose pose : {face::HeadPose{0.3f, 0, 0}, face::HeadPose{0, -0.2f, 0}, face::HeadPose{0, 0, 0.4f},
                                    face::HeadPose{0.25f, 0.15f, -0.1f}}) {
    const glm::quat q = headRotation(pose);
    EXPECT_NEAR(glm::length(q), 1.0f, 1e-5f);
    for (const glm::vec3& p : face::genericFace().positions) {
      const glm::vec3 expected = face::applyHeadPose(pose, p);
      const glm::vec3 got = q * (p - face::kNeckPivot) + face::kNeckPivot;
      ASSERT_NEAR(glm::length(got - expected), 0.0f, 1e-5f);
    }
  }
}

// The .glb's texture is not under test here: a small one keeps the encoding quick.
ImageRGBA smallTexture() {
  ImageRGBA image(8, 8);
  std::fill(image.data.begin(), image.data.end(), uint8_t(200));
  return image;
}

// animation.glb as `track` writes it, re-read with tinygltf itself.
TEST(TrackAnimationGlb, HeadRotationChannelAboutTheNeckPivot) {
  const face::FaceMesh& mesh = face::genericFace();
  const face::AuBasis& basis = face::genericAuBasis();
  std::vector<gltf::MorphTarget> targets;
  for (const face::AuTarget& t : basis.targets) targets.push_back({t.name, t.delta});
  constexpr int kFrames = 7;
  gltf::GlbOptions options;
  options.animation.fps = 12.5;
  std::vector<face::HeadPose> poses;
  for (int f = 0; f < kFrames; ++f) {
    std::vector<float> w(targets.size(), 0.0f);
    w[basis.index("AU12")] = f / float(kFrames - 1);
    options.animation.weightsPerFrame.push_back(w);
    poses.push_back({0.05f * f, -0.03f * f, 0.02f * f});
    options.animation.rotationsPerFrame.push_back(headRotation(poses.back()));
  }
  options.animation.pivot = face::kNeckPivot;
  const std::string bytes = gltf::encodeGlb(mesh, smallTexture(), targets, options);

  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                          static_cast<unsigned int>(bytes.size())))
      << err;
  ASSERT_EQ(model.meshes.size(), 1u);
  EXPECT_EQ(model.meshes[0].primitives[0].targets.size(), basis.targets.size());
  ASSERT_EQ(model.animations.size(), 1u);
  const tinygltf::Animation& a = model.animations[0];
  ASSERT_EQ(a.channels.size(), 2u);
  const tinygltf::AnimationChannel* weights = nullptr;
  const tinygltf::AnimationChannel* rotation = nullptr;
  for (const auto& c : a.channels) (c.target_path == "weights" ? weights : rotation) = &c;
  ASSERT_TRUE(weights && rotation);
  ASSERT_EQ(rotation->target_path, "rotation");
  EXPECT_EQ(model.nodes.at(weights->target_node).mesh, 0) << "the weights drive the mesh's node";
  const tinygltf::Node& head = model.nodes.at(rotation->target_node);
  EXPECT_EQ(head.mesh, -1);
  ASSERT_EQ(head.children, std::vector<int>{weights->target_node}) << "the mesh's node hangs under the head node";
  ASSERT_EQ(model.scenes.at(0).nodes, std::vector<int>{rotation->target_node});

  auto floats = [&](int accessor) {
    const tinygltf::Accessor& acc = model.accessors.at(accessor);
    const tinygltf::BufferView& view = model.bufferViews.at(acc.bufferView);
    const float* data = reinterpret_cast<const float*>(model.buffers.at(view.buffer).data.data() + view.byteOffset +
                                                       acc.byteOffset);
    return std::vector<float>(data, data + acc.count * tinygltf::GetNumComponentsInType(acc.type));
  };
  const tinygltf::AnimationSampler& rs = a.samplers.at(rotation->sampler);
  const tinygltf::AnimationSampler& ws = a.samplers.at(weights->sampler);
  EXPECT_EQ(rs.interpolation, "LINEAR");
  const std::vector<float> times = floats(rs.input);
  ASSERT_EQ(times.size(), static_cast<size_t>(kFrames)) << "one keyframe per frame";
  EXPECT_EQ(floats(ws.input), times);
  for (int f = 0; f < kFrames; ++f) EXPECT_NEAR(times[f], f / 12.5, 1e-6);
  EXPECT_EQ(model.accessors.at(rs.output).type, TINYGLTF_TYPE_VEC4);
  const std::vector<float> quats = floats(rs.output);
  ASSERT_EQ(quats.size(), static_cast<size_t>(4 * kFrames));
  EXPECT_EQ(floats(ws.output).size(), kFrames * basis.targets.size());

  // Each keyframe's world transform T(head) R T(mesh node) moves the face as
  // applyHeadPose moves it.
  auto translation = [](const tinygltf::Node& n) {
    return n.translation.size() == 3 ? glm::vec3(n.translation[0], n.translation[1], n.translation[2]) : glm::vec3(0);
  };
  const glm::vec3 headAt = translation(head), meshAt = translation(model.nodes.at(weights->target_node));
  for (int f = 0; f < kFrames; ++f) {
    const glm::quat q(quats[4 * f + 3], quats[4 * f], quats[4 * f + 1], quats[4 * f + 2]);  // glTF: x, y, z, w
    for (const char* name : {"nose_tip", "contour_05", "forehead_top", "eye_left_outer"}) {
      const glm::vec3 p = mesh.point(name);
      const glm::vec3 world = headAt + q * (p + meshAt);
      EXPECT_NEAR(glm::length(world - face::applyHeadPose(poses[f], p)), 0.0f, 1e-5f) << name << " frame " << f;
    }
  }

  // The reader of ours still reads the face and its weights out of it.
  const auto path = std::filesystem::path(::testing::TempDir()) / ("track_face_test_" + std::to_string(::getpid()) + ".glb");
  gltf::writeGlb(path.string(), mesh, smallTexture(), targets, options);
  const gltf::GlbFace back = gltf::readGlb(path.string());
  std::filesystem::remove(path);
  EXPECT_EQ(back.mesh.vertexCount(), mesh.vertexCount());
  EXPECT_EQ(back.targets.size(), basis.targets.size());
  EXPECT_EQ(back.animation.weightsPerFrame.size(), static_cast<size_t>(kFrames));
}

TEST(TrackAnimationGlb, RefusesRotationsThatDoNotMatchTheFrames) {
  const face::FaceMesh& mesh = face::genericFace();
  std::vector<gltf::MorphTarget> targets{{"AU12", face::genericAuBasis().targets[face::genericAuBasis().index("AU12")].delta}};
  gltf::GlbOptions options;
  options.animation.weightsPerFrame = {{0.0f}, {0.5f}, {1.0f}};
  options.animation.rotationsPerFrame = {glm::quat(1, 0, 0, 0), glm::quat(1, 0, 0, 0)};
  const ImageRGBA skin = smallTexture();
  EXPECT_THROW((void)gltf::encodeGlb(mesh, skin, targets, options), Error);
  options.animation.rotationsPerFrame.push_back(glm::quat(0, 0, 0, 0));
  EXPECT_THROW((void)gltf::encodeGlb(mesh, skin, targets, options), Error);
  options.animation.rotationsPerFrame.back() = glm::quat(1, 0, 0, 0);
  EXPECT_NO_THROW((void)gltf::encodeGlb(mesh, skin, targets, options));
}

// Regions built round the generic face's features as seen under a known map (scale
// 140 px per face unit, y flipped, shifted): the 39 points land on the map's images
// of the generic's own.
TEST(TrackFitPoints, PlacedFromTheRegionsOfAKnownFace) {
  const face::FaceMesh& m = face::genericFace();
  auto image = [](const glm::vec3& p) { return motion::Point{220.0 + 140.0 * p.x, 170.0 - 140.0 * p.y}; };
  auto box = [&](std::initializer_list<const char*> names, double padX, double padY, bool quad) {
    double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
    for (const char* n : names) {
      const motion::Point q = image(m.point(n));
      x0 = std::min(x0, q.x), x1 = std::max(x1, q.x), y0 = std::min(y0, q.y), y1 = std::max(y1, q.y);
    }
    x0 -= padX, x1 += padX, y0 -= padY, y1 += padY;
    if (quad) return std::vector<motion::Point>{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    const double mx = 0.5 * (x0 + x1);
    return std::vector<motion::Point>{{x0, y0}, {mx, y0 - 1}, {x1, y0}, {x1, y1}, {mx, y1 + 1}, {x0, y1}};
  };
  motion::FaceRegions r;
  r[motion::RegionId::Face] = {{60, 40}, {380, 40}, {360, 320}, {80, 320}};
  r[motion::RegionId::EyeLeft] = box({"eye_left_inner", "eye_left_outer", "eye_left_top", "eye_left_bottom"}, 5, 6, true);
  r[motion::RegionId::EyeRight] = box({"eye_right_inner", "eye_right_outer", "eye_right_top", "eye_right_bottom"}, 5, 6, true);
  r[motion::RegionId::BrowLeft] = box({"brow_left_inner", "brow_left_middle", "brow_left_outer"}, 3, 4, false);
  r[motion::RegionId::BrowRight] = box({"brow_right_inner", "brow_right_middle", "brow_right_outer"}, 3, 4, false);
  r[motion::RegionId::Mouth] = box({"mouth_right_corner", "mouth_left_corner", "upper_lip_right_peak",
                                    "upper_lip_left_peak", "upper_lip_outer", "lower_lip_outer"},
                                   4, 4, false);
  const fit::FittingPoints points = fittingPointsFromRegions(r, m);
  for (int i = 0; i < face::kFittingPointCount; ++i) {
    const motion::Point expected = image(m.point(face::kFittingPoints[i]));
    EXPECT_NEAR(points[i].x, expected.x, 1e-3) << face::kFittingPoints[i];
    EXPECT_NEAR(points[i].y, expected.y, 1e-3) << face::kFittingPoints[i];
  }
}

}  // namespace
}  // namespace facsimile::track
