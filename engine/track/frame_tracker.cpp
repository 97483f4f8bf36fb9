#include "track/frame_tracker.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "flow/metrics.h"
#include "flow/roi.h"
#include "motion/regions_json.h"

namespace facsimile::track {

void checkNeutralFrames(int frames) {
  if (frames < 1 || frames > kMaxNeutralFrames)
    throw InputError("--neutral-frames " + std::to_string(frames) + ": expected 1.." +
                     std::to_string(kMaxNeutralFrames));
}

// One stretch of frames with a tracked face, from the frame its regions belong to.
struct FrameTracker::Track {
  ImageF anchor;  // the anchor frame (working image), for the tracker's photometric staleness check
  motion::RegionTracker tracker;  // in the face frame's pixels
  motion::ActionUnitEstimator actions;
  FaceFrame frame;
  int framesBefore = 0;  // frames tracked under the face frames placed before this one
  // The last tracked frame's landmarks in input pixels (the face frame may be placed
  // again between frames), and in its working image.
  std::optional<motion::Landmarks> points;
  motion::Landmarks pointsInFrame{};
};

FrameTracker::FrameTracker(const FrameTrackerSettings& settings, int width, int height, StageTimes* times)
    : settings_(settings),
      width_(width),
      height_(height),
      workWidth_(faceFrameSize().width),
      workHeight_(faceFrameSize().height),
      times_(times ? times : &scratchTimes_),
      landmarksLoading_(settings.regions ? std::future<motion::LandmarkDetector>()
                                         : std::async(std::launch::async, [] { return motion::LandmarkDetector(); })),
      flow_(settings.backend, settings.flow, settings.flowContext, settings.device),
      flows_(flow_),
      identities_(settings.fps),
      intensities_(motion::actionUnitNames().size(), 0.0),
      curves_(motion::actionUnitNames().size()) {
  checkNeutralFrames(settings.neutralFrames);
  try {
    flow::checkFramePair(ImageF(width, height), ImageF(width, height), settings.flow);
    flow::checkFramePair(ImageF(workWidth_, workHeight_), ImageF(workWidth_, workHeight_), settings.flow);
  } catch (const InputError& e) {
    throw InputError("frames of " + std::to_string(width) + "x" + std::to_string(height) + ": " + e.what());
  }
  if (settings.regions)
    motion::validateRegions(*settings.regions, width, height, "the first frame's regions");
  else
    detector_.emplace(), landmarks_.emplace(landmarksLoading_.get());
  // The flows' buffers before the first frame; with given regions the first
  // region of interest is known, with the cascades it is not yet.
  const flow::Roi roi = settings.regions
                            ? roiOf(FaceFrame::around(*settings.regions, width, height).toFace(*settings.regions))
                            : flow::Roi{0, 0, 0, 0};
  flow_.reserve(workWidth_, workHeight_, roi.width, roi.height);
  lookAhead_ = settings.lookAhead == FrameTrackerSettings::LookAhead::Always || flow_.worksBesideHost();
}

FrameTracker::~FrameTracker() = default;

const motion::FaceRegions* FrameTracker::regions() const {
  return tracked_ && track_ ? &regionsInput_ : nullptr;
}

const motion::Landmarks* FrameTracker::landmarks() const {
  return tracked_ && track_ && track_->points ? &*track_->points : nullptr;
}

const motion::RegionFits* FrameTracker::velocities() const {
  return tracked_ && track_ && !started_ ? &velocitiesInput_ : nullptr;
}

const flow::FlowField* FrameTracker::flow() const {
  if (!haveFlow_) return nullptr;
  if (!flowInFace_) return &step_[shown_];
  if (!flowInputMade_) {
    flowFrame_.flowToInput(step_[shown_].flow, flowInput_.flow);
    flowInputMade_ = true;
  }
  return &flowInput_;
}

void FrameTracker::toWorking(const ImageF& gray, ImageF& out) {
  track_->frame.resample(gray, out, resampleScratch_);
}

double lostResidual(const motion::FitResult& face) {
  return 3.0 + 0.5 * std::hypot(face.params.a[0], face.params.a[3]);
}

const motion::ActionUnitEstimator* FrameTracker::actions() const {
  return tracked_ && track_ ? &track_->actions : nullptr;
}

namespace {

// The cut test's sample of `gray`: every k-th pixel of every k-th row (kCutDifference).
void cutSample(const ImageF& gray, ImageF& out) {
  const int k = std::max(1, (gray.width + kCutWidth - 1) / kCutWidth);
  const int w = (gray.width + k - 1) / k, h = (gray.height + k - 1) / k;
  if (out.width != w || out.height != h) out = ImageF(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) out.at(x, y) = gray.at(x * k, y * k);
}

bool isCut(const ImageF& before, const ImageF& after) {
  return flow::compareImages(before, after).meanAbs > kCutDifference;
}

// The face's model still explains the flow.
bool faceHolds(const motion::FitResult& face) { return face.ok && face.rmse <= lostResidual(face); }

}  // namespace

flow::Roi FrameTracker::roiOf(const motion::FaceRegions& regions) const {
  const flow::Box box = regionsBox(regions);
  // Regions that have drifted off the frame with a face walking out of it (the face
  // is then lost): the whole frame, until they are given or found again.
  if (!(box.maxX >= 0.0 && box.maxY >= 0.0 && box.minX <= workWidth_ && box.minY <= workHeight_))
    return flow::wholeFrame(workWidth_, workHeight_);
  // Room for the face's translation until the tracker re-anchors (kReanchorDistance)
  // and for a feature's own motion (a jaw drop) beyond the box (kRoiMargin); the
  // region is moved with the face when it comes nearer its edge than that
  // (followFace).
  return flow::roiAround(box, flow::kRoiMargin + static_cast<int>(motion::RegionTracker::kReanchorDistance),
                         workWidth_, workHeight_, settings_.flow);
}

void FrameTracker::followFace() {
  const flow::Box box = regionsBox(track_->tracker.regions());
  const flow::Roi& roi = flows_.roi();
  const double margin = flow::kRoiMargin;
  const bool insideLeft = box.minX - margin >= roi.x || roi.x == 0;
  const bool insideRight = box.maxX + margin <= roi.x + roi.width || roi.x + roi.width == workWidth_;
  const bool insideTop = box.minY - margin >= roi.y || roi.y == 0;
  const bool insideBottom = box.maxY + margin <= roi.y + roi.height || roi.y + roi.height == workHeight_;
  if (!(insideLeft && insideRight && insideTop && insideBottom)) {
    withdrawAhead();  // computed on the old region
    flows_.setRoi(roiOf(track_->tracker.regions()));
  }
}

const motion::Landmarks& FrameTracker::locateLandmarks(const ImageF& work) {
  Track& t = *track_;
  const motion::FaceSquare quad = motion::squareOfQuad(t.tracker.regions()[motion::RegionId::Face]);
  // Landmarks that have left the tracked face (a face lost to them, not to the flow)
  // start again from its quad.
  motion::Landmarks found;
  bool placed = false;
  if (t.points) {
    motion::Landmarks last;
    for (size_t i = 0; i < last.size(); ++i) last[i] = t.frame.toFace((*t.points)[i]);
    const motion::FaceSquare square = motion::squareAround(last);
    if (motion::onFace(square, quad)) found = landmarks_->locate(work, square), placed = true;
  }
  // The face cascade's box is not the one the predictor learnt from.
  if (!placed) found = landmarks_->locateFromRough(work, quad);
  if (!t.points) t.points.emplace();
  for (size_t i = 0; i < found.size(); ++i) (*t.points)[i] = t.frame.toInput(found[i]);
  t.pointsInFrame = found;
  return t.pointsInFrame;
}

void FrameTracker::withdrawAhead() {
  if (!ahead_ || !ahead_->submitted) return;
  ahead_->submitted = false;
  ++withdrawn_;
  flows_.withdrawNext();
}

void FrameTracker::startTrack(const motion::FaceRegions& regions, const ImageF& gray) {
  motion::ActionUnitOptions options;
  options.neutralFrames = settings_.neutralFrames;
  options.fps = settings_.fps;
  FaceFrame frame;
  const motion::FaceRegions inFrame = placeFrame(regions, gray, frame);
  track_ = std::make_unique<Track>(Track{work_, motion::RegionTracker(inFrame, workWidth_, workHeight_),
                                         motion::ActionUnitEstimator(inFrame, options), frame});
  regionsInput_ = frame.toInput(track_->tracker.regions());
  ++tracks_;
  identities_.startTrack(regionsInput_[motion::RegionId::Face], frames_, cutSinceTracked_);
  cutSinceTracked_ = false;
}

motion::FaceRegions FrameTracker::placeFrame(const motion::FaceRegions& regions, const ImageF& gray,
                                             FaceFrame& frame) {
  frame = FaceFrame::around(regions, width_, height_);
  frame.resample(gray, work_, resampleScratch_);
  motion::FaceRegions inFrame = frame.toFace(regions);
  flows_.start(work_, roiOf(inFrame));
  return inFrame;
}

void FrameTracker::reframe(const ImageF& gray) {
  withdrawAhead();  // in the old frame
  FaceFrame frame;
  const motion::FaceRegions inFrame = placeFrame(regionsInput_, gray, frame);
  track_->framesBefore += track_->tracker.frames();
  track_->tracker = motion::RegionTracker(inFrame, workWidth_, workHeight_);
  track_->anchor = work_;
  track_->frame = frame;
}

bool FrameTracker::search(const cv::Mat& colour, const ImageF& gray) {
  motion::Detection detection;
  if (!detector_->detect(colour, detection)) return false;
  try {
    motion::validateRegions(detection.regions, width_, height_, "--init auto");
  } catch (const InputError&) {
    return false;  // a face too small or cut by the border: keep looking
  }
  startTrack(detection.regions, gray);
  // The first frame's landmarks, on the input: for the 3D face's fit to this frame
  // (track_run.h) and as the next frame's square.
  if (landmarks_) {
    const motion::FaceSquare face = motion::squareOfQuad(detection.regions[motion::RegionId::Face]);
    const motion::Landmarks found = landmarks_->locateFromRough(gray, face);
    if (motion::onFace(motion::squareAround(found), face)) track_->points = found;
  }
  detection_ = detection;
  return true;
}

void FrameTracker::add(const cv::Mat& colour, const ImageF& gray) {
  begin(colour, gray);
  finish();
}

void FrameTracker::begin(const cv::Mat& colour, const ImageF& gray) {
  if (begun_) throw Error("FrameTracker::begin before the last frame's finish");
  // The frame finish() looked ahead to, or another one: then its flows are not these.
  if (ahead_ && (ahead_->gray != &gray || gray.width != width_ || gray.height != height_)) withdrawAhead();
  const bool lookedAhead = ahead_.has_value() && ahead_->gray == &gray;
  const bool submitted = lookedAhead && ahead_->submitted;
  const bool aheadCut = lookedAhead && ahead_->cut;
  ahead_.reset();
  if (gray.width != width_ || gray.height != height_)
    throw InputError("frame " + std::to_string(frames_ + 1) + " is " + std::to_string(gray.width) + "x" +
                     std::to_string(gray.height) + ", the first was " + std::to_string(width_) + "x" +
                     std::to_string(height_));
  bool cut = aheadCut;
  if (lookedAhead) {
    std::swap(sample_, aheadSample_);  // taken when it was looked ahead to
  } else {
    StageClock clock(times_->fit);
    cutSample(gray, sample_);
    if (!previousSample_.empty()) cut = isCut(previousSample_, sample_);
  }
  if (submitted) std::swap(work_, aheadWork_);  // resampled when its flows were submitted
  if (track_ && !cut && !submitted) {
    StageClock clock(times_->flow);
    toWorking(gray, work_);
    flows_.submitNext(work_, step_[1 - shown_], fromAnchor_[1 - shown_]);
  }
  begun_ = {&colour, &gray, cut};
}

void FrameTracker::finish(const ImageF* upcoming) {
  if (!begun_) throw Error("FrameTracker::finish without a begin");
  // A frame of another size is begin()'s to refuse: nothing is started for it.
  if (upcoming && upcoming->width == width_ && upcoming->height == height_) {
    StageClock clock(times_->fit);
    cutSample(*upcoming, aheadSample_);
    ahead_ = Ahead{upcoming, isCut(sample_, aheadSample_), false};
  }
  try {
    finishFrame();
  } catch (...) {
    // What threw left the track as it was: the next frame's flows start afresh.
    try {
      withdrawAhead();
    } catch (const std::exception&) {
      // The failure that stopped the frame is the one to report.
    }
    ahead_.reset();
    throw;
  }
}

void FrameTracker::finishFrame() {
  const Begun frame = *begun_;
  begun_.reset();
  const cv::Mat& colour = *frame.colour;
  const ImageF& gray = *frame.gray;
  const bool cut = frame.cut;
  const ImageF& work = work_;  // this frame in the track's face frame (begin())
  ++frames_;
  cutSinceTracked_ = cutSinceTracked_ || cut;
  tracked_ = started_ = haveFlow_ = flowInFace_ = flowInputMade_ = false;
  detection_.reset();
  if (track_) {
    if (!cut) {
      {
        StageClock clock(times_->flow);
        flows_.finishNext();
        shown_ = 1 - shown_;
        // The next frame's flows, while this one's are fitted (finish(upcoming)).
        if (ahead_ && !ahead_->cut && lookAhead_) {
          toWorking(*ahead_->gray, aheadWork_);
          flows_.submitNext(aheadWork_, step_[1 - shown_], fromAnchor_[1 - shown_]);
          ahead_->submitted = true;
        }
      }
      haveFlow_ = flowInFace_ = true;
      flowFrame_ = track_->frame;
      motion::RegionTracker& tracker = track_->tracker;
      // The fits are the tracker's defaults, which do not weight by the flows'
      // covariance: TrackFlows leaves it out.
      // A chained step flow (TrackFlows) that loses the face gets one more try
      // through the whole pyramid, from the tracker as it was, before the face is
      // called lost: a fast turn the anchor flows' difference misses.
      std::optional<motion::RegionTracker> before;
      {
        StageClock clock(times_->fit);
        if (flows_.lastStepChained()) before = tracker;
        tracker.step(step_[shown_].flow, nullptr, fromAnchor_[shown_].flow, nullptr, track_->anchor, work);
      }
      if (before && !faceHolds(tracker.velocities()[motion::RegionId::Face])) {
        {
          StageClock clock(times_->flow);
          withdrawAhead();  // chained on the step flow redone here
          flows_.redoStep(step_[shown_]);
        }
        StageClock clock(times_->fit);
        tracker = *before;
        tracker.step(step_[shown_].flow, nullptr, fromAnchor_[shown_].flow, nullptr, track_->anchor, work);
      }
      {
        StageClock clock(times_->fit);
        if (tracker.anchorStale()) {
          withdrawAhead();  // from the old anchor
          tracker.reanchor();
          flows_.reanchor(roiOf(tracker.regions()));
          track_->anchor = work;
          ++reanchors_;
        } else {
          // The anchor holds while the face moves on without a re-anchoring (an eye
          // closed, a zoom): the region must still hold it.
          followFace();
        }
      }
      const motion::Landmarks* points = nullptr;
      if (landmarks_) {
        StageClock clock(times_->landmarks);
        points = &locateLandmarks(work);
      }
      {
        StageClock clock(times_->au);
        track_->actions.addFrame(track_->tracker.velocities(), track_->tracker.regions(), &work, points);
      }
      regionsInput_ = track_->frame.toInput(track_->tracker.regions());
      velocitiesInput_ = track_->frame.toInput(track_->tracker.velocities());
      tracked_ = faceHolds(track_->tracker.velocities()[motion::RegionId::Face]);
      if (tracked_) {
        identities_.follow(regionsInput_[motion::RegionId::Face], frames_);
        cutSinceTracked_ = false;
      }
      // A face that leaves its frame's margin, or grows or shrinks past the
      // tolerance, gets a new frame from the next frame on.
      if (tracked_ && !track_->frame.holds(track_->tracker.regions())) {
        StageClock clock(times_->fit);
        reframe(gray);
        ++reframes_;
      }
    }
    state_ = tracked_ ? "tracking" : cut ? "scene cut" : "face lost";
    if (!tracked_) {
      withdrawAhead();  // the track ends or starts again here
      if (detector_) {
        track_.reset();  // look for the face again, in this frame already
      } else {
        // Given regions have nothing to find them again with: this frame is not
        // tracked, and tracking goes on from where they are, anchored here.
        StageClock clock(times_->fit);
        reframe(gray);
        state_ += "; tracking on from here";
      }
    }
  } else if (settings_.flowWithoutFace && !previous_.empty() && !cut) {
    StageClock clock(times_->flow);
    flow_.compute(previous_, gray, step_[shown_]);
    haveFlow_ = true;
  }
  if (!track_) {
    {
      StageClock clock(detector_ ? times_->detect : times_->fit);
      if (detector_)
        search(colour, gray);
      else
        startTrack(*settings_.regions, gray);
    }
    tracked_ = started_ = track_ != nullptr;
    state_ = tracked_ ? "face found" : "searching for a face";
  }
  if (tracked_ && !track_->actions.calibrated())
    state_ = "learning the neutral face (" +
             std::to_string(std::min(track_->framesBefore + track_->tracker.frames(), settings_.neutralFrames)) + "/" +
             std::to_string(settings_.neutralFrames) + ")";
  for (size_t i = 0; i < intensities_.size(); ++i) {
    intensities_[i] = tracked_ ? track_->actions.intensities()[i] : 0.0;
    curves_[i].push_back(static_cast<float>(intensities_[i]));
  }
  std::swap(previousSample_, sample_);
  if (settings_.flowWithoutFace) previous_ = gray;
}

}  // namespace facsimile::track
