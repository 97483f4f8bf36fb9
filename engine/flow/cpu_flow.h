// CpuFlow — the slot API of flow::gpu::GpuFlow (load frames into slots, compute
// several flows between them) on the CPU reference, with the same names, requests
// and results: each loaded frame's band-passed pyramid is built once and reused by
// every flow from or to it, and a region of interest (flow/roi.h) crops it.
#pragma once

#include <span>
#include <utility>
#include <vector>

#include "core/image.h"
#include "flow/params.h"
#include "flow/request_check.h"
#include "flow/roi.h"
#include "flow/types.h"

namespace facsimile::flow::cpu {

class CpuFlow {
 public:
  explicit CpuFlow(const FlowParams& params);

  // As GpuFlow::load: the frame, or its crop `roi`, into slot 0..kFlowSlots-1; the
  // pyramid is built by the next compute(). Throws InputError for a frame or region
  // the flow cannot work on, Error for a slot out of range.
  void load(int slot, const ImageF& gray);
  void load(int slot, const ImageF& gray, const Roi& roi);
  // As GpuFlow::compute(requests): every request's flow, full-frame fields with NaN
  // outside the region, chained and kept as FlowRequest says. Throws Error for an
  // empty slot, slots that do not match, or a chain without its kept flow.
  void compute(std::span<const FlowRequest> requests);
  // As GpuFlow::submit / finish: submit() checks the requests and keeps them,
  // finish() computes them (on the caller's thread: the CPU has no device to work
  // beside it). In between, load() and submit() throw Error.
  void submit(std::span<const FlowRequest> requests);
  void finish();
  // As GpuFlow::cancel: drops the submitted requests uncomputed; the flow kept
  // before stays kept.
  void cancel();

  // CPU wall time of the last compute() by stage.
  [[nodiscard]] const StageTimes& lastTimes() const { return times_; }
  [[nodiscard]] const FlowParams& params() const { return params_; }

 private:
  struct Slot {
    bool loaded = false;
    int frameWidth = 0, frameHeight = 0;
    Roi roi;
    ImageF pending;  // the frame, until compute() builds its pyramid
    std::vector<ImageF> bandpass;  // each level's band-pass, cropped to its levelRoi
    std::vector<std::pair<int, int>> origins;  // each level's crop origin
  };

  FlowParams params_;
  std::vector<Slot> slots_;
  std::vector<FlowRequest> submitted_;
  std::vector<int> chainedOn_;  // of each submitted request (checkChains)
  bool inFlight_ = false;
  KeptFlow kept_;
  ImageF keptFlow_;  // on the region's pixels
  StageTimes times_;
};

}  // namespace facsimile::flow::cpu
