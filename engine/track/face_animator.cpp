#include "track/face_animator.h"

#include <algorithm>
#include <cmath>
#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>
#include <opencv2/imgproc.hpp>

#include "track/face_from_frame.h"
#include "track/head_pose_from_face.h"
#include "track/stage_times.h"
#include "core/error.h"
#include "export/gltf_export.h"
#include "motion/action_units.h"

namespace facsimile::track {

FaceAnimator::FaceAnimator(const gpu::Context& context, fit::FaceAssets face, bool personal, int size, int frameWidth)
    : personal_(personal), renderer_(context), focal_(assumedFocalPixels(frameWidth)) {
  render::checkRenderSize(context, size, size);
  view_.mode = render::RenderMode::Textured;
  view_.width = view_.height = size;
  show(std::move(face));
  // One frame now: lavapipe compiles a pipeline's machine code on its first draw,
  // which belongs with the set-up, not in a video's first frame.
  renderer_.render(face_.mesh.positions, view_, rendered_);
}

void FaceAnimator::show(fit::FaceAssets face) {
  face_ = std::move(face);
  renderer_.setMesh(face_.mesh);
  renderer_.setTexture(face_.texture);
  positions_.resize(face_.mesh.vertexCount());
  // Framed on the neutral face and its four extreme turns (see the header):
  // Camera::framing fits their bounding sphere, which leaves the face small; zoom
  // until the neutral face spans kFaceShare of the picture's height or a turned one
  // would touch its border (the projection scales nearly as 1/distance, so three
  // rounds land within a pixel).
  std::vector<glm::vec3> reach;
  const float turn = glm::radians(face::kHeadAngleDegrees);
  for (const face::HeadPose pose : {face::HeadPose{turn, 0, 0}, face::HeadPose{-turn, 0, 0}, face::HeadPose{0, turn, 0},
                                    face::HeadPose{0, -turn, 0}})
    for (const glm::vec3& p : face_.mesh.positions) reach.push_back(face::applyHeadPose(pose, p));
  view_.camera = render::Camera::framing(face_.mesh.positions, 1.0f);
  constexpr float kFaceShare = 0.85f, kReachShare = 0.98f;
  for (int round = 0; round < 3; ++round) {
    const glm::mat4 clip = view_.camera.projection(1.0f) * view_.camera.view();
    auto extent = [&](const std::vector<glm::vec3>& points, bool height) {
      float most = 0.0f;  // the largest |x| or |y| in normalised device coordinates
      for (const glm::vec3& p : points) {
        const glm::vec4 q = clip * glm::vec4(p, 1.0f);
        most = std::max(most, std::abs((height ? q.y : std::max(std::abs(q.x), std::abs(q.y))) / q.w));
      }
      return std::max(most, 1e-3f);
    };
    // The face is centred, so its height in the picture is twice its largest |y|.
    view_.camera.zoom(std::min(kFaceShare / extent(face_.mesh.positions, true), kReachShare / extent(reach, false)));
  }
  const auto& columns = motion::actionUnitNames();
  targetOf_.assign(columns.size(), -1);
  // An AU read on each side as well (AU12_L, AU12_R) moves the face by its sides, which
  // add up to the AU on both: by both and by its sides it would move twice.
  for (size_t c = 0; c < columns.size(); ++c) {
    const std::string& au = columns[c];
    const bool bySides =
        motion::readOnEachSide(au) && face_.basis.index(au + "_L") >= 0 && face_.basis.index(au + "_R") >= 0;
    targetOf_[c] = bySides ? -1 : face_.basis.index(au);
  }
}

std::string FaceAnimator::fitToFrame(const cv::Mat& colour, const motion::FaceRegions& regions, int frame,
                                     const motion::Landmarks* landmarks) {
  personal_ = true;  // one try: a refused fit is not retried on every later frame
  const std::string name = "frame " + std::to_string(frame);
  try {
    // The landmarks outline the person's own features; the regions place the generic
    // face's points by its own proportions (an animated face's large eyes then lie
    // partly outside the mesh's lids, and a closing lid carries the iris down with it).
    show(faceFromFrame(colour, regions, frame, landmarks));
    return face_.description;
  } catch (const std::exception& e) {
    face_.description += " (the fit to " + name + " was refused: " + e.what() + ")";
    return face_.description;
  }
}

void FaceAnimator::startTrack(const std::vector<motion::Point>& faceQuad) { reference_ = faceQuad; }

const cv::Mat& FaceAnimator::frame(const std::vector<double>* intensities, const std::vector<motion::Point>* faceQuad) {
  const size_t targets = face_.basis.targets.size();
  std::vector<float> weights(targets, 0.0f);
  face::AuIntensities aus;
  face::HeadPose pose;
  {
    StageClock clock(deformMs_);
    if (intensities) {
      // OpenFace's 0-5 to the face's 0..1 (AuScale::OpenFace: r/5), clamped: the
      // tracker's readings are not bounded by construction.
      for (size_t c = 0; c < targetOf_.size() && c < intensities->size(); ++c) {
        if (targetOf_[c] < 0) continue;
        const float w = std::clamp(static_cast<float>((*intensities)[c] / 5.0), 0.0f, 1.0f);
        weights[targetOf_[c]] = w;
        if (w > 0.0f) aus[face_.basis.targets[targetOf_[c]].name] = w;
      }
    }
    if (faceQuad && !reference_.empty()) {
      pose = headPoseFromFaceQuad(reference_, *faceQuad, focal_);
      pose.pitch = 0.0f;  // not read: an expression moves its cue as much (see the header)
    }
    setHeadAus(pose, aus);
    face::deform(face_.mesh, face_.basis, aus, positions_);
  }
  weights_.push_back(std::move(weights));
  rotations_.push_back(headRotation(face::headPose(aus)));
  {
    StageClock clock(renderMs_);
    renderer_.render(positions_, view_, rendered_);
    const cv::Mat rgba(rendered_.height, rendered_.width, CV_8UC4, rendered_.data.data());
    cv::cvtColor(rgba, picture_, cv::COLOR_RGBA2BGR);
  }
  return picture_;
}

void FaceAnimator::dropLastKeyframe() {
  if (weights_.empty()) return;
  weights_.pop_back();
  rotations_.pop_back();
}

void FaceAnimator::writeGlb(const std::string& path, double fps, const std::string& name) const {
  std::vector<gltf::MorphTarget> targets;
  targets.reserve(face_.basis.targets.size());
  for (const face::AuTarget& t : face_.basis.targets) targets.push_back({t.name, t.delta});
  gltf::GlbOptions options;
  options.name = "face";
  options.animation.name = name;
  options.animation.fps = fps;
  options.animation.weightsPerFrame = weights_;
  options.animation.rotationsPerFrame = rotations_;
  options.animation.pivot = face::kNeckPivot;
  gltf::writeGlb(path, face_.mesh, face_.texture, targets, options);
}

}  // namespace facsimile::track
