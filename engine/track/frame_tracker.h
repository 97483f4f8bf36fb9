// The per-frame loop of tracking, one frame at a time: the six regions tracked
// (paper §4.3-4.4), their motion, Table 2's actions and the AUs (§4.5). `facsimile
// track` (track/track_run.cpp) feeds it a whole input and writes what it says
// into files; the viewer (app/view/) feeds it the frames it shows, under play,
// pause and step. One loop for both, so both read the same AUs.
//
// Each frame: a scene cut (mean absolute grey difference above kCutDifference) or a
// lost face (the face model's residual above lostResidual) ends the track; with
// automatic regions the cascades look for a face again at once, in that frame,
// with given regions tracking goes on from where they are, anchored there. Within
// a track, the two flows a frame needs (previous → current, anchor → current) come
// from TrackFlows (track/track_flows.h): each frame's pyramid built once, on a region
// of interest round the face; the tracker re-anchors when its anchor goes stale
// (motion::RegionTracker::anchorStale).
//
// Within a track everything but the cut test runs in the face's own frame
// (track/face_frame.h): each frame resampled so that the face has a canonical size,
// the flows, fits, photometric checks and AU measures on that working image. What
// the tracker says (regions(), velocities(), flow()) is mapped back to the input's
// pixels. A face that leaves its frame's margin or changes its size beyond the
// tolerance gets a new frame, placed round it on that frame: a re-anchoring.
#pragma once

#include <future>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/image.h"
#include "flow/flow_runner.h"
#include "flow/params.h"
#include "flow/types.h"
#include "motion/face_landmarks.h"
#include "motion/action_units.h"
#include "motion/face_detector.h"
#include "motion/face_regions.h"
#include "motion/region_tracker.h"
#include "track/face_frame.h"
#include "track/face_identity.h"
#include "track/stage_times.h"
#include "track/track_flows.h"

namespace facsimile::track {

// The face is lost (confidence 0 in the track's files) when its planar model leaves
// more RMS residual than 3 px plus half its motion in that frame: flow errors grow
// with the motion, and on Megamind's fast head turns (5-6 px a frame, 300-px faces)
// a fixed 3 px dropped a well-tracked face a dozen times.
double lostResidual(const motion::FitResult& face);

// A cut: consecutive frames whose mean absolute grey difference exceeds this (a
// head turning fast changes a 440×330 frame by ~10). Measured on every k-th pixel of
// every k-th row, k the whole factor that brings the width to kCutWidth or under:
// a mean over a 1080p frame's two million pixels says no more than over its
// 440-wide sample, and costs the whole frame's memory traffic twice a frame.
constexpr double kCutDifference = 30.0;
constexpr int kCutWidth = 440;

// The frames at rest that Table 2's thresholds are learnt from
// (FrameTrackerSettings::neutralFrames): 1..kMaxNeutralFrames. Throws InputError
// naming --neutral-frames and the value otherwise; every command that takes the
// option checks it before any work.
constexpr int kMaxNeutralFrames = 1000;
void checkNeutralFrames(int frames);

struct FrameTrackerSettings {
  // Regions on the first frame; none: the cascades find the face (track --init
  // auto), again after every cut or loss.
  std::optional<motion::FaceRegions> regions;
  flow::FlowParams flow;
  flow::Backend backend = flow::Backend::Gpu;
  int neutralFrames = 10;  // ActionUnitOptions::neutralFrames
  double fps = 25.0;
  // Also compute the flow between frames while no face is tracked (the viewer's
  // overlay shows it); `track` has no use for it.
  bool flowWithoutFace = false;
  // finish(upcoming)'s look-ahead: where the flows run beside the fits (a GPU,
  // flow::FlowRunner::worksBesideHost), or always. On a CPU device such as lavapipe the
  // flows and the fits share the cores, and starting one beside the other bought
  // nothing (bench track on this 2-core machine: 27.4 fps with it, 28.5 without,
  // means of nine runs), so there it is left to the look-ahead's test.
  enum class LookAhead { BesideHost, Always };
  LookAhead lookAhead = LookAhead::BesideHost;
  // The flows' device (flow::FlowRunner), shared with other trackers; null: their
  // own, on `device` (gpu::ContextOptions::device; empty: the default choice).
  gpu::Context* flowContext = nullptr;
  std::string device;
};

class FrameTracker {
 public:
  // For width×height frames; InputError for given regions that do not fit them, a
  // flow that cannot run on them or settings out of range. `times`, if given, gets
  // the wall time of the flow, fit, detect and AU stages added to it.
  FrameTracker(const FrameTrackerSettings& settings, int width, int height, StageTimes* times = nullptr);
  ~FrameTracker();
  FrameTracker(const FrameTracker&) = delete;
  FrameTracker& operator=(const FrameTracker&) = delete;

  // The next frame (the size of the first; InputError otherwise).
  void add(const cv::Mat& colour, const ImageF& gray);
  // add() in two halves, so that a caller can work on the last frame's results while
  // this frame's flows run on the device: begin() checks the frame and starts them,
  // finish() takes them and does the rest. In between every accessor still tells of
  // the frame before, and `colour` and `gray` must stay as they are.
  //
  // finish(upcoming) also looks ahead (FrameTrackerSettings::lookAhead): `upcoming`
  // is the grey frame the next begin() will be given (the same image, unchanged
  // until then). Its flows start as soon as this frame's are in, so this frame's
  // region fits run while the device works on the next ones. Where the fits then
  // change what those flows must be — a re-anchoring, a moved region of interest, a
  // redone step, a lost face — they are withdrawn (TrackFlows::withdrawNext) and
  // begin() starts the right ones. The results are the same either way, to the bit.
  void begin(const cv::Mat& colour, const ImageF& gray);
  void finish(const ImageF* upcoming = nullptr);

  [[nodiscard]] int frames() const { return frames_; }
  // The last frame has a tracked face.
  [[nodiscard]] bool tracked() const { return tracked_; }
  // A track began on the last frame: its regions are where the track starts (given,
  // or found by the cascades), with no motion yet.
  [[nodiscard]] bool startedTrack() const { return started_; }
  // The last frame's regions and its frame-to-frame fits, in the input's pixels, and
  // its AU estimator: null where it has no tracked face (velocities also on a
  // track's first frame).
  [[nodiscard]] const motion::FaceRegions* regions() const;
  [[nodiscard]] const motion::RegionFits* velocities() const;
  [[nodiscard]] const motion::ActionUnitEstimator* actions() const;
  // The last frame's 68 landmarks in the input's pixels (automatic mode, a tracked
  // frame; a track's first frame too); null otherwise.
  [[nodiscard]] const motion::Landmarks* landmarks() const;
  // The face the cascades found on the last frame, when startedTrack() in automatic mode.
  [[nodiscard]] const std::optional<motion::Detection>& detection() const { return detection_; }
  // The flow from the frame before to the last one (null where none was computed:
  // the first frame, a cut, a frame without a track unless flowWithoutFace). Within
  // a track it is computed in the face's frame on the region of interest only, and
  // given here in the input's pixels, NaN outside.
  [[nodiscard]] const flow::FlowField* flow() const;
  // The last frame's AU intensities, 0-5 in motion::actionUnitNames() order (0
  // where no face is tracked or while the neutral frames are being learnt).
  [[nodiscard]] const std::vector<double>& intensities() const { return intensities_; }
  // Per AU (same order), its intensity in every frame so far.
  [[nodiscard]] const std::vector<std::vector<float>>& curves() const { return curves_; }
  // One line on the state: "tracking", "learning the neutral face (4/10)",
  // "searching for a face", "face lost; tracking on from here".
  [[nodiscard]] const std::string& state() const { return state_; }
  [[nodiscard]] int tracks() const { return tracks_; }        // stretches of tracking so far
  // The last tracked frame's face (aus.csv's face_id; track/face_identity.h): 0, 1, ...
  // by first appearance; -1 before any.
  [[nodiscard]] int faceId() const { return identities_.current(); }
  [[nodiscard]] int reanchors() const { return reanchors_; }  // stale anchors moved to a later frame
  [[nodiscard]] int reframes() const { return reframes_; }    // face frames placed again within a track
  // Flows that finish(upcoming) started ahead and then withdrew: each cost a frame's
  // flows for nothing.
  [[nodiscard]] int withdrawn() const { return withdrawn_; }

 private:
  struct Track;
  bool search(const cv::Mat& colour, const ImageF& gray);
  // `regions` in the input's pixels.
  void startTrack(const motion::FaceRegions& regions, const ImageF& gray);
  // A face frame placed round `regions` (the input's pixels) on `gray`, its working
  // image in work_ and the flows anchored there; returns the regions in it.
  motion::FaceRegions placeFrame(const motion::FaceRegions& regions, const ImageF& gray, FaceFrame& frame);
  // The track goes on in a new face frame round its face, from this frame (`gray`,
  // the input) on.
  void reframe(const ImageF& gray);
  // The working image of `gray` under the track's face frame, into `out`.
  void toWorking(const ImageF& gray, ImageF& out);
  // The flows' region of interest round `regions`, with room for the motion until
  // the tracker re-anchors.
  [[nodiscard]] flow::Roi roiOf(const motion::FaceRegions& regions) const;
  // Moves the region of interest with the face when the tracked regions come within
  // kRoiMargin of its edge (the frame's edge aside).
  void followFace();
  void finishFrame();
  // Takes back the next frame's flows submitted ahead by finish(upcoming), if any.
  void withdrawAhead();
  // This frame's 68 landmarks in the working image `work`, from the last frame's
  // square round them, or from the face quad's where there are none or they have
  // left it; kept in the track (input pixels) for the next frame.
  const motion::Landmarks& locateLandmarks(const ImageF& work);

  FrameTrackerSettings settings_;
  int width_, height_;           // the input's
  int workWidth_, workHeight_;   // the face frame's working image
  StageTimes scratchTimes_;
  StageTimes* times_;
  // Before flow_: with --init auto the landmark model (0.6 s) loads while the flow's
  // pipelines are made (most of a run's set-up on lavapipe, on every core but at
  // its end).
  std::future<motion::LandmarkDetector> landmarksLoading_;
  flow::FlowRunner flow_;
  TrackFlows flows_;
  std::optional<motion::FaceDetector> detector_;
  std::optional<motion::LandmarkDetector> landmarks_;  // with the detector (--init auto)
  std::unique_ptr<Track> track_;
  FaceIdentities identities_;
  bool cutSinceTracked_ = false;  // a scene cut since the last tracked frame
  std::optional<motion::Detection> detection_;
  ImageF previous_;  // the frame before, whole: only for flowWithoutFace
  // The cut test's samples (kCutWidth) of the frame before, the frame begun and the
  // one looked ahead to.
  ImageF previousSample_, sample_, aheadSample_;
  // Two pairs of flows: the last frame's (shown_), and the next frame's, which the
  // device fills while the last one's are still in use.
  flow::FlowField step_[2], fromAnchor_[2];
  int shown_ = 0;
  bool lookAhead_ = false;  // settings_.lookAhead, for this device
  bool haveFlow_ = false, tracked_ = false, started_ = false;
  bool flowInFace_ = false;  // the shown flow is in flowFrame_'s pixels, not the input's
  FaceFrame flowFrame_;
  int frames_ = 0, tracks_ = 0, reanchors_ = 0, reframes_ = 0, withdrawn_ = 0;
  // The working images of the frame begun and of the one looked ahead to.
  ImageF work_, aheadWork_;
  cv::Mat resampleScratch_;  // FaceFrame::resample's
  // The last frame's regions and fits in the input's pixels (regions(), velocities()),
  // and its flow there, made when asked for (flow()).
  motion::FaceRegions regionsInput_;
  motion::RegionFits velocitiesInput_;
  mutable flow::FlowField flowInput_;
  mutable bool flowInputMade_ = false;
  std::vector<double> intensities_;
  std::vector<std::vector<float>> curves_;
  std::string state_;
  // Between begin() and finish(): the frame, and whether it follows a cut.
  struct Begun {
    const cv::Mat* colour;
    const ImageF* gray;
    bool cut;
  };
  std::optional<Begun> begun_;
  // From finish(upcoming) to the next begin(): the frame looked ahead to, whether it
  // follows a cut, and whether its flows are on the device.
  struct Ahead {
    const ImageF* gray;
    bool cut;
    bool submitted;
  };
  std::optional<Ahead> ahead_;
};

}  // namespace facsimile::track
