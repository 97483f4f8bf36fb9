#include "track/track_flows.h"

#include "core/error.h"

namespace facsimile::track {

// The anchor, the previous frame, the last step flow's first frame and the new one.
static_assert(flow::kFlowSlots >= 4, "TrackFlows needs four slots");

int TrackFlows::freeSlot() const {
  // Not the last finished step flow's first frame either: redoStep() may need it
  // again after a withdrawNext().
  for (int slot = 0; slot < flow::kFlowSlots; ++slot)
    if (slot != anchor_ && slot != previous_ && slot != stepFrom_) return slot;
  return 0;  // unreachable: kFlowSlots > 3
}

void TrackFlows::load(int slot, const ImageF& frame) {
  runner_->load(slot, frame, roi_);
  frames_[slot] = frame;
}

void TrackFlows::start(const ImageF& frame, const flow::Roi& roi) {
  if (submitted()) throw Error("TrackFlows::start with a next() submitted");
  const int slot = freeSlot();
  runner_->load(slot, frame, roi);  // throws before anything changes
  frames_[slot] = frame;
  roi_ = roi;
  anchor_ = previous_ = slot;
  kept_ = false;
  stepFrom_ = -1;
  stepChained_ = false;
}

void TrackFlows::reanchor(const flow::Roi& roi) {
  if (previous_ < 0) throw Error("TrackFlows::reanchor before start");
  if (submitted()) throw Error("TrackFlows::reanchor with a next() submitted");
  anchor_ = previous_;
  if (!(roi == roi_)) setRoi(roi);
}

void TrackFlows::setRoi(const flow::Roi& roi) {
  if (previous_ < 0) throw Error("TrackFlows::setRoi before start");
  if (submitted()) throw Error("TrackFlows::setRoi with a next() submitted");
  const flow::Roi old = roi_;
  roi_ = roi;
  kept_ = false;  // the slots are loaded again: the backend drops the kept flow
  try {
    load(previous_, frames_[previous_]);
    if (anchor_ != previous_) load(anchor_, frames_[anchor_]);
  } catch (...) {
    roi_ = old;
    throw;
  }
}

void TrackFlows::next(const ImageF& frame, flow::FlowField& step, flow::FlowField& fromAnchor) {
  submitNext(frame, step, fromAnchor);
  finishNext();
}

void TrackFlows::submitNext(const ImageF& frame, flow::FlowField& step, flow::FlowField& fromAnchor) {
  if (previous_ < 0) throw Error("TrackFlows::next before start");
  if (submittedSlot_ >= 0) throw Error("TrackFlows::submitNext before the last one's finishNext");
  const int slot = freeSlot();
  load(slot, frame);
  if (anchor_ == previous_) {
    const flow::FlowRequest request{previous_, slot, &step, nullptr, -1, chained_, false};
    runner_->submit(std::span(&request, 1));
  } else {
    const flow::FlowRequest requests[] = {{anchor_, slot, &fromAnchor, nullptr, -1, chained_, false},
                                          {previous_, slot, &step, nullptr, kept_ ? anchor_ : -1, false, false}};
    runner_->submit(requests);
  }
  submittedSlot_ = slot;
  submittedChained_ = anchor_ != previous_ && kept_;
  submittedStep_ = &step;
  submittedFromAnchor_ = &fromAnchor;
}

void TrackFlows::finishNext() {
  if (submittedSlot_ < 0) throw Error("TrackFlows::finishNext without a submitNext");
  const int slot = submittedSlot_;
  submittedSlot_ = -1;
  runner_->finish();
  if (anchor_ == previous_) *submittedFromAnchor_ = *submittedStep_;
  stepFrom_ = previous_;
  stepChained_ = submittedChained_;
  previous_ = slot;
  kept_ = chained_;
}

void TrackFlows::withdrawNext() {
  if (submittedSlot_ < 0) throw Error("TrackFlows::withdrawNext without a submitNext");
  runner_->cancel();
  submittedSlot_ = -1;
  submittedStep_ = submittedFromAnchor_ = nullptr;
}

void TrackFlows::redoStep(flow::FlowField& step) {
  if (stepFrom_ < 0 || submittedSlot_ >= 0) throw Error("TrackFlows::redoStep without a finished next()");
  const flow::FlowRequest request{stepFrom_, previous_, &step, nullptr, -1, false, false};
  runner_->compute(std::span(&request, 1));
  kept_ = false;  // a compute without keep drops the kept flow
  stepChained_ = false;
}

}  // namespace facsimile::track
