#include "flow/cpu_flow.h"

#include <chrono>
#include <string>

#include "core/error.h"
#include "flow/cpu.h"
#include "flow/request_check.h"

namespace facsimile::flow::cpu {

CpuFlow::CpuFlow(const FlowParams& params) : params_(params), slots_(kFlowSlots) { validate(params_); }

void CpuFlow::load(int slot, const ImageF& gray) { load(slot, gray, wholeFrame(gray.width, gray.height)); }

void CpuFlow::load(int slot, const ImageF& gray, const Roi& roi) {
  if (slot < 0 || slot >= kFlowSlots)
    throw Error("flow slot " + std::to_string(slot) + " out of range 0.." + std::to_string(kFlowSlots - 1));
  checkFramePair(gray, gray, params_);
  checkRoi(roi, gray.width, gray.height, params_);
  if (inFlight_) throw Error("CpuFlow::load with requests submitted: finish() them first");
  Slot& s = slots_[slot];
  kept_.dropSlot(slot);
  s.pending = gray;
  s.bandpass.clear();
  s.frameWidth = gray.width;
  s.frameHeight = gray.height;
  s.roi = roi;
  s.loaded = true;
}

void CpuFlow::compute(std::span<const FlowRequest> requests) {
  submit(requests);
  finish();
}

void CpuFlow::submit(std::span<const FlowRequest> requests) {
  if (inFlight_) throw Error("CpuFlow::submit with requests submitted: finish() them first");
  for (const FlowRequest& r : requests) checkRequest(r, slots_);
  chainedOn_ = checkChains(requests, kept_);
  submitted_.assign(requests.begin(), requests.end());
  inFlight_ = true;
}

void CpuFlow::cancel() {
  inFlight_ = false;
  submitted_.clear();
  chainedOn_.clear();
}

void CpuFlow::finish() {
  if (!inFlight_) return;
  inFlight_ = false;
  const std::vector<FlowRequest> requests = std::move(submitted_);
  const std::vector<int> chainedOn = std::move(chainedOn_);
  submitted_.clear();
  using Clock = std::chrono::steady_clock;
  times_ = {};
  const auto t0 = Clock::now();
  for (Slot& s : slots_) {
    if (!s.loaded || !s.bandpass.empty()) continue;
    // The band-pass of each whole level, then its crop (as GpuFlow).
    s.bandpass = bandpassPyramid(s.pending, params_);
    s.origins.clear();
    for (size_t l = 0; l < s.bandpass.size(); ++l) {
      const Roi crop = levelRoi(s.roi, s.frameWidth, s.frameHeight, static_cast<int>(l));
      if (crop.width != s.bandpass[l].width || crop.height != s.bandpass[l].height) {
        ImageF cropped;
        cropImage(s.bandpass[l], crop, cropped);
        s.bandpass[l] = std::move(cropped);
      }
      s.origins.emplace_back(crop.x, crop.y);
    }
    s.pending = ImageF();
  }
  times_.bandpass = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  times_.valid = true;
  // Each flow on the region's pixels, for the requests chained on it.
  std::vector<ImageF> onRegion(requests.size());
  KeptFlow kept;
  ImageF keptFlow;
  for (size_t i = 0; i < requests.size(); ++i) {
    const FlowRequest& r = requests[i];
    const Slot &from = slots_[r.from], &to = slots_[r.to];
    ImageF start;
    if (chainedOn[i] >= 0) {
      const auto t1 = Clock::now();
      start = flowBetween(keptFlow_, onRegion[chainedOn[i]]);
      times_.warp += std::chrono::duration<double, std::milli>(Clock::now() - t1).count();
    }
    FlowField flow = flowFromPyramids(from.bandpass, to.bandpass, params_, r.trace, &times_, from.origins,
                                      chainedOn[i] >= 0 ? &start : nullptr);
    onRegion[i] = flow.flow;
    if (r.keep) {
      kept = {r.from, r.to};
      keptFlow = flow.flow;
    }
    if (!r.covariance) flow.covariance = ImageF();
    if (from.roi == wholeFrame(from.frameWidth, from.frameHeight))
      *r.out = std::move(flow);
    else
      placeField(flow, from.roi, from.frameWidth, from.frameHeight, *r.out);
  }
  kept_ = kept;
  keptFlow_ = std::move(keptFlow);
}

}  // namespace facsimile::flow::cpu
