#include "app/view/tracking_session.h"

#include <algorithm>
#include <string>

#include "app/track_outputs.h"
#include "core/error.h"
#include "flow/metrics.h"
#include "motion/action_units.h"
#include "motion/region_tracker.h"

namespace facsimile::app::view {

namespace {

// track_pipeline.cpp's cut: consecutive frames whose mean absolute grey difference
// exceeds this (a head turning fast changes a 440x330 frame by ~10).
constexpr double kCutDifference = 30.0;

}  // namespace

// One stretch of frames with a tracked face, from the frame its regions belong to.
struct TrackingSession::Track {
  ImageF first;  // the anchor frame
  motion::RegionTracker tracker;
  motion::ActionUnitEstimator actions;
  bool anchoredOnPrevious = false;  // re-anchored on the frame before this one
};

TrackingSession::TrackingSession(const SessionSettings& settings, int width, int height)
    : settings_(settings),
      width_(width),
      height_(height),
      flow_(settings.backend, settings.flow),
      intensities_(motion::actionUnitNames().size(), 0.0),
      curves_(motion::actionUnitNames().size()) {
  if (settings.neutralFrames < 1 || settings.neutralFrames > 1000)
    throw InputError("--neutral-frames: expected 1..1000");
  try {
    flow::checkFramePair(ImageF(width, height), ImageF(width, height), settings.flow);
  } catch (const InputError& e) {
    throw InputError("frames of " + std::to_string(width) + "x" + std::to_string(height) + ": " + e.what());
  }
  if (settings.regions)
    motion::validateRegions(*settings.regions, width, height, "the first frame's regions");
  else
    detector_.emplace();
}

TrackingSession::~TrackingSession() = default;

const motion::FaceRegions* TrackingSession::regions() const {
  return tracked_ && track_ ? &track_->tracker.regions() : nullptr;
}

void TrackingSession::startTrack(const motion::FaceRegions& regions, const ImageF& gray) {
  motion::ActionUnitOptions options;
  options.neutralFrames = settings_.neutralFrames;
  options.fps = settings_.fps;
  track_ = std::make_unique<Track>(
      Track{gray, motion::RegionTracker(regions, width_, height_), motion::ActionUnitEstimator(regions, options)});
  ++tracks_;
}

bool TrackingSession::search(const cv::Mat& colour, const ImageF& gray) {
  motion::Detection detection;
  if (!detector_->detect(colour, detection)) return false;
  try {
    motion::validateRegions(detection.regions, width_, height_, "the face found");
  } catch (const InputError&) {
    return false;  // too small or cut by the border: keep looking
  }
  startTrack(detection.regions, gray);
  return true;
}

void TrackingSession::add(const cv::Mat& colour, const ImageF& gray) {
  if (gray.width != width_ || gray.height != height_)
    throw InputError("frame " + std::to_string(frames_ + 1) + " is " + std::to_string(gray.width) + "x" +
                     std::to_string(gray.height) + ", the first was " + std::to_string(width_) + "x" +
                     std::to_string(height_));
  ++frames_;
  const bool cut = !previous_.empty() && flow::compareImages(previous_, gray).meanAbs > kCutDifference;
  haveFlow_ = !previous_.empty() && !cut;
  if (haveFlow_) flow_.compute(previous_, gray, step_);
  tracked_ = false;
  if (track_) {
    if (!cut) {
      if (track_->anchoredOnPrevious)
        fromFirst_ = step_;  // the same pair
      else
        flow_.compute(track_->first, gray, fromFirst_);
      track_->anchoredOnPrevious = false;
      track_->tracker.step(step_.flow, &step_.covariance, fromFirst_.flow, &fromFirst_.covariance);
      if (track_->tracker.anchorStale()) {
        track_->tracker.reanchor();
        track_->first = gray;
        track_->anchoredOnPrevious = true;
      }
      track_->actions.addFrame(track_->tracker.velocities(), track_->tracker.regions());
      const motion::FitResult& face = track_->tracker.velocities()[motion::RegionId::Face];
      tracked_ = face.ok && face.rmse <= lostResidual(face);
    }
    state_ = tracked_ ? "tracking" : cut ? "scene cut" : "face lost";
    if (!tracked_) {
      if (detector_) {
        track_.reset();  // look for the face again, in this frame already
      } else {
        // Given regions have nothing to find them again with: tracking goes on from
        // where they are, anchored here.
        track_->tracker.reanchor();
        track_->first = gray;
        track_->anchoredOnPrevious = true;
        state_ += "; tracking on from here";
      }
    }
  }
  if (!track_) {
    if (detector_)
      search(colour, gray);
    else
      startTrack(*settings_.regions, gray);
    tracked_ = track_ != nullptr;
    state_ = tracked_ ? "face found" : "searching for a face";
  }
  if (tracked_ && !track_->actions.calibrated())
    state_ = "learning the neutral face (" +
             std::to_string(std::min(track_->tracker.frames(), settings_.neutralFrames)) + "/" +
             std::to_string(settings_.neutralFrames) + ")";
  for (size_t i = 0; i < intensities_.size(); ++i) {
    intensities_[i] = tracked_ ? track_->actions.intensities()[i] : 0.0;
    curves_[i].push_back(static_cast<float>(intensities_[i]));
  }
  previous_ = gray;
}

}  // namespace facsimile::app::view
