// animation.glb: the 3D face with one morph target per AU, their weights keyed every
// frame at the video's rate, and the head's rotation (track/face_animator.h keeps the
// keyframes; the run drops a frame's keyframe when its frame could not be written).
// Written at the end, over the frames the other files hold.
#pragma once

#include <string>

#include "track/face_animator.h"
#include "track/track_sink.h"

namespace facsimile::track {

class GltfSink final : public TrackSink {
 public:
  GltfSink(const FaceAnimator& animator, std::string path, double fps, std::string name)
      : animator_(&animator), path_(std::move(path)), fps_(fps), name_(std::move(name)) {}
  void write(const TrackedFrame&, StageTimes&) override {}
  void finish(StageTimes& times) override;
  [[nodiscard]] std::vector<std::string> files() const override { return {path_}; }

 private:
  const FaceAnimator* animator_;
  std::string path_;
  double fps_;
  std::string name_;
};

}  // namespace facsimile::track
