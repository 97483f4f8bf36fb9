// The tracking behind the viewer: frames in one at a time as they are shown, the six
// regions tracked (paper §4.3-4.4), their motion and the AU intensities (§4.5) out,
// with the flow of the last step kept for the overlay and every AU's curve so far.
//
// The per-frame logic is app/track_pipeline.cpp's (`facsimile track`), without its
// files: the same engine pieces (FlowRunner, motion::RegionTracker anchored on the
// track's first frame, motion::ActionUnitEstimator, motion::FaceDetector for
// automatic regions), the same scene-cut test, lost-face test (lostResidual) and
// re-anchoring. The viewer needs it frame by frame under its own control (play,
// pause, step, restart) rather than as one call over a whole input.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/flow_options.h"
#include "core/image.h"
#include "flow/params.h"
#include "flow/types.h"
#include "motion/face_detector.h"
#include "motion/face_regions.h"

namespace facsimile::app::view {

struct SessionSettings {
  // Regions on the first frame; none: the cascades find the face (track --init auto),
  // again after every cut or loss.
  std::optional<motion::FaceRegions> regions;
  flow::FlowParams flow;
  Backend backend = Backend::Gpu;
  int neutralFrames = 10;  // ActionUnitOptions::neutralFrames
  double fps = 25.0;
};

class TrackingSession {
 public:
  // For width x height frames; InputError for given regions that do not fit them or
  // a flow that cannot run on them.
  TrackingSession(const SessionSettings& settings, int width, int height);
  ~TrackingSession();
  TrackingSession(const TrackingSession&) = delete;
  TrackingSession& operator=(const TrackingSession&) = delete;

  // The next frame (same size as the first; InputError otherwise).
  void add(const cv::Mat& colour, const ImageF& gray);

  [[nodiscard]] int frames() const { return frames_; }
  // The last frame has a tracked face.
  [[nodiscard]] bool tracked() const { return tracked_; }
  // Its regions (null when no face is tracked in it).
  [[nodiscard]] const motion::FaceRegions* regions() const;
  // The flow from the frame before to the last one (null on the first frame and
  // after a scene cut).
  [[nodiscard]] const flow::FlowField* flow() const { return haveFlow_ ? &step_ : nullptr; }
  // The last frame's AU intensities, 0-5 in motion::actionUnitNames() order (0 where
  // no face is tracked or while the neutral frames are being learnt).
  [[nodiscard]] const std::vector<double>& intensities() const { return intensities_; }
  // Per AU (same order), its intensity in every frame so far.
  [[nodiscard]] const std::vector<std::vector<float>>& curves() const { return curves_; }
  // One line on the tracker's state: "tracking", "learning the neutral face (4/10)",
  // "searching for a face", "lost; tracking on from here".
  [[nodiscard]] const std::string& state() const { return state_; }
  // Stretches of tracking so far (a cut or a lost face ends one).
  [[nodiscard]] int tracks() const { return tracks_; }

 private:
  struct Track;
  bool search(const cv::Mat& colour, const ImageF& gray);
  void startTrack(const motion::FaceRegions& regions, const ImageF& gray);

  SessionSettings settings_;
  int width_, height_;
  FlowRunner flow_;
  std::optional<motion::FaceDetector> detector_;
  std::unique_ptr<Track> track_;
  ImageF previous_;
  flow::FlowField step_, fromFirst_;
  bool haveFlow_ = false, tracked_ = false;
  int frames_ = 0, tracks_ = 0;
  std::vector<double> intensities_;
  std::vector<std::vector<float>> curves_;
  std::string state_;
};

}  // namespace facsimile::app::view
