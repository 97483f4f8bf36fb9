// The 3D face of `facsimile track` (issue 5; paper §3 and Fig. 12's right column):
// the generic face fitted to the video's first tracked frame (or the user's own,
// --photo/--face) and textured with it, each frame deformed by the AUs the tracker
// read (engine/face deform, OpenFace's 0-5 scale → r/5) and turned by the head pose
// read off the tracked face quad (track/head_pose_from_face.h, AU51-56), rendered
// offscreen at a square of the frame's height; and the same frames as the keyframes
// of animation.glb.
//
// Decisions:
//  - The face: with --photo or --face it is the user's, from the first frame on.
//    Otherwise the generic face (its own skin) stands in until the first frame with
//    a tracked face, and that frame's fit replaces it from then on (for the whole
//    animation.glb too: the file holds one mesh). The 39 points come from the
//    tracked regions (track/fit_points_from_regions.h says why). A fit the frame
//    refuses (a face too small to fit) keeps the stand-in and says so.
//  - Frames without a tracked face show the neutral face, head straight (AUs 0, no
//    pose): a lost face is not an expression, and holding the last pose would show a
//    read that no longer holds. In animation.glb they are keyframes of weight 0.
//  - The head pose is read against each track's first frame, taken as frontal:
//    its yaw and roll (AU51/52, AU55/56), not its pitch. On the synthetic
//    sequences, whose head never moves, the face quad's top-to-bottom width ratio
//    (pitch's cue) moved 5.6% under the surprise's jaw drop and 2.9% under the
//    smile — a 6° and a 3° nod that did not happen — while the left-to-right height
//    ratio (yaw's cue) stayed within 0.15% (under 0.3°): symmetric expressions
//    stretch the face up and down, not one side. So the 3D face turns and tilts
//    with the head but does not nod.
//  - The camera is framed once per face, on the neutral face and its four extreme
//    head turns, so that an expression or a turn moves within the picture.
#pragma once

#include <glm/gtc/quaternion.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "fit/face_source.h"
#include "face/action_units.h"
#include "motion/face_landmarks.h"
#include "motion/face_regions.h"
#include "render/renderer.h"

namespace facsimile::gpu {
class Context;
}

namespace facsimile::track {

class FaceAnimator {
 public:
  // `face` is shown from the start; `personal`: it is the user's and is never
  // replaced by a fit to the video. `size`: the square picture's side (checked
  // against the device). `frameWidth` sets the assumed focal length.
  FaceAnimator(const gpu::Context& context, fit::FaceAssets face, bool personal, int size, int frameWidth);

  // Whether the face still waits for a fit to the video's first tracked frame.
  [[nodiscard]] bool waitingForFit() const { return !personal_; }
  // Fits the generic face to this frame (8-bit BGR) and shows it from now on: from
  // the face's 68 landmarks where they are given (the 39 fitting points of the
  // iBUG markup, as `fit --points`), else from its regions; returns the line that
  // says what was done.
  std::string fitToFrame(const cv::Mat& colour, const motion::FaceRegions& regions, int frame,
                         const motion::Landmarks* landmarks = nullptr);

  // A track starts on this frame: its face quad is the frontal reference.
  void startTrack(const std::vector<motion::Point>& faceQuad);
  // One frame: the tracker's AU intensities (0-5, motion::actionUnitNames() order)
  // and its face quad, both null without a tracked face. Returns the picture
  // (8-bit BGR, size×size), valid until the next call; records the keyframe.
  const cv::Mat& frame(const std::vector<double>* intensities, const std::vector<motion::Point>* faceQuad);
  // Forgets the last keyframe: its frame could not be written to the other files,
  // and animation.glb holds the frames they hold.
  void dropLastKeyframe();

  // animation.glb: the face, one morph target per AU target, the keyframes at `fps`
  // (weights r/5 by name, the head rotation about the neck pivot).
  void writeGlb(const std::string& path, double fps, const std::string& name) const;

  [[nodiscard]] const std::string& description() const { return face_.description; }
  [[nodiscard]] int keyframes() const { return static_cast<int>(weights_.size()); }
  // Wall time spent so far, milliseconds.
  [[nodiscard]] double deformMs() const { return deformMs_; }
  [[nodiscard]] double renderMs() const { return renderMs_; }

 private:
  void show(fit::FaceAssets face);

  fit::FaceAssets face_;
  bool personal_;
  render::Renderer renderer_;
  render::View view_;
  double focal_;
  std::vector<int> targetOf_;  // per tracker AU column: its basis target, -1 if the face has none
  std::vector<motion::Point> reference_;
  std::vector<glm::vec3> positions_;
  ImageRGBA rendered_;
  cv::Mat picture_;
  std::vector<std::vector<float>> weights_;
  std::vector<glm::quat> rotations_;
  double deformMs_ = 0.0, renderMs_ = 0.0;
};

}  // namespace facsimile::track
