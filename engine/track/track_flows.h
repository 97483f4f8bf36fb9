// What a tracked frame asks of the flow: the step and anchor flows of one frame,
// each frame's pyramid built once (paper §4.3's tracking, DESIGN's anchoring).
#pragma once

#include <array>

#include "core/image.h"
#include "flow/roi.h"
#include "flow/types.h"
#include "flow/flow_runner.h"

namespace facsimile::track {

// The two flows every frame of an anchored track needs (track/frame_tracker.cpp,
// motion::RegionTracker::step): previous → current, the velocities, and anchor →
// current, the placement. Each frame is loaded once; the anchor's pyramid stays in
// its slot until the next anchoring and the current frame's becomes the next one's
// previous, so a frame costs one band-passed pyramid and two flows, all in one
// submission. With a region of interest (flow/roi.h) every flow is computed on it
// and placed into full-frame fields, NaN outside. The flows come without their
// covariance (FlowRequest::covariance): the tracker's fits do not weight by it.
//
// Chained (the default): anchor → current goes through the whole pyramid, and
// previous → current starts from the flow between anchor → previous (kept from the
// frame before) and anchor → current (flow::cpu::flowBetween), refined at full
// resolution only on its own two frames (FlowRequest::via). A frame then costs one
// flow through the pyramid and one level more. On the synthetic sequences the AUs
// read are the same to three digits; on Megamind's face the chained step flow's
// grey-level residual is 4-9% above the pyramid's (tests/gpu/flow_slots_test.cpp).
// (The other way round, anchor → current from
// anchor → previous plus previous → current, drifts: where the texture is too weak
// for the refinement to correct it, the sum of the steps' errors grows without end.)
// Not chained, both flows go through the whole pyramid. The first frame after
// (re-)anchoring, or after the region moved, has no kept flow and takes the pyramid.
class TrackFlows {
 public:
  explicit TrackFlows(flow::FlowRunner& runner, bool chained = true) : runner_(&runner), chained_(chained) {}

  // Anchors on `frame` (a new track, or re-anchoring on a frame next() has not
  // seen): it is the anchor and the previous frame of the next next().
  void start(const ImageF& frame, const flow::Roi& roi);
  // Re-anchors on the frame last given to next(), with `roi` from now on; that
  // frame is loaded again only if the region changed.
  void reanchor(const flow::Roi& roi);
  // Moves the region without re-anchoring (the face nears the old one's edge): the
  // anchor and the previous frame are loaded again, cropped to `roi`.
  void setRoi(const flow::Roi& roi);
  // The next frame: previous → frame into `step`, anchor → frame into `fromAnchor`
  // (one flow, copied, when the anchor is the previous frame).
  void next(const ImageF& frame, flow::FlowField& step, flow::FlowField& fromAnchor);
  // next() in two halves (FlowRunner::submit, finish): the flows run on the device
  // from submitNext() until finishNext() fills `step` and `fromAnchor`, which must
  // live until then and still hold the frame before's flows in between. Nothing
  // else may be called in between.
  void submitNext(const ImageF& frame, flow::FlowField& step, flow::FlowField& fromAnchor);
  void finishNext();
  // Takes back what submitNext() began (FlowRunner::cancel): the flows computed
  // ahead for a frame whose predecessor then re-anchored, moved the region or redid
  // its step. Everything is as it was before submitNext(), the kept anchor flow
  // included.
  void withdrawNext();
  [[nodiscard]] bool submitted() const { return submittedSlot_ >= 0; }
  // Whether the last finished next()'s step flow was chained (refined from the
  // anchor flows); a submitted one does not count until finishNext().
  [[nodiscard]] bool lastStepChained() const { return stepChained_; }
  // The last next()'s step flow again, through the whole pyramid, into `step`: for a
  // frame whose chained step lost the face. The next frame's step is not chained.
  void redoStep(flow::FlowField& step);

  [[nodiscard]] const flow::Roi& roi() const { return roi_; }
  [[nodiscard]] bool started() const { return anchor_ >= 0; }

 private:
  [[nodiscard]] int freeSlot() const;
  void load(int slot, const ImageF& frame);

  flow::FlowRunner* runner_;
  bool chained_;
  flow::Roi roi_;
  int anchor_ = -1, previous_ = -1;
  // The backend holds anchor → previous (FlowRequest::keep): only when chained, from
  // the second next() of a track or region on, until a redoStep().
  bool kept_ = false;
  // Between submitNext() and finishNext(): the new frame's slot, whether its step
  // flow is chained, and where the one flow goes when the anchor is the previous frame.
  int submittedSlot_ = -1;
  bool submittedChained_ = false;
  // The last finished next()'s step flow: its first frame, and whether it was
  // chained. A submitted next() changes them only when it finishes.
  int stepFrom_ = -1;
  bool stepChained_ = false;
  flow::FlowField *submittedStep_ = nullptr, *submittedFromAnchor_ = nullptr;
  // Each slot's frame, to load it again when the region moves.
  std::array<ImageF, flow::kFlowSlots> frames_;
};

}  // namespace facsimile::track
