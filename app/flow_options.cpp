#include "app/flow_options.h"

#include <charconv>

#include "core/error.h"
#include "flow/cpu.h"

namespace facsimile::app {

flow::FlowParams FlowOptions::params() const {
  flow::FlowParams p = flow::preset(preset);
  if (!overrides.empty()) flow::applyOverrides(p, overrides);
  return p;
}

void addFlowOptions(CLI::App& command, FlowOptions& options) {
  command.add_option("--preset", options.preset, "parameter preset: paper or facsimile")
      ->capture_default_str();
  command.add_option("--set", options.overrides,
                     std::string("override parameters: name=value,... (") + flow::kParameterNames + ")");
}

void addBackendOption(CLI::App& command, Backend& backend) {
  static const std::map<std::string, Backend> kNames{{"gpu", Backend::Gpu}, {"cpu", Backend::Cpu}};
  command.add_option("--backend", backend, "gpu (Vulkan compute) or cpu (the reference)")
      ->transform(CLI::IsMember(kNames, CLI::ignore_case) & CLI::Transformer(kNames, CLI::ignore_case))
      ->default_str("gpu");
}

std::string& deviceOption() {
  static std::string device;
  return device;
}

std::unique_ptr<gpu::Context> makeContext() {
  gpu::ContextOptions options;
  options.device = deviceOption();
  return std::make_unique<gpu::Context>(options);
}

FlowRunner::FlowRunner(Backend backend, const flow::FlowParams& params, gpu::Context* context) : params_(params) {
  if (backend == Backend::Gpu) {
    if (!context) {
      ownContext_ = makeContext();
      context = ownContext_.get();
    }
    context_ = context;
    gpu_.emplace(*context_, params);
  } else {
    cpu_.emplace(params);
  }
}

void FlowRunner::compute(const ImageF& a, const ImageF& b, flow::FlowField& out) {
  if (gpu_) gpu_->compute(a, b, out);
  else out = flow::cpu::computeFlow(a, b, params_);
}

void FlowRunner::load(int slot, const ImageF& gray) {
  if (gpu_) gpu_->load(slot, gray);
  else cpu_->load(slot, gray);
}

void FlowRunner::load(int slot, const ImageF& gray, const flow::Roi& roi) {
  if (gpu_) gpu_->load(slot, gray, roi);
  else cpu_->load(slot, gray, roi);
}

void FlowRunner::reserve(int width, int height, int regionWidth, int regionHeight) {
  if (gpu_) gpu_->reserve(width, height, regionWidth, regionHeight);
}

void FlowRunner::compute(std::span<const flow::FlowRequest> requests) {
  submit(requests);
  finish();
}

void FlowRunner::submit(std::span<const flow::FlowRequest> requests) {
  if (gpu_) gpu_->submit(requests);
  else cpu_->submit(requests);
}

void FlowRunner::finish() {
  if (gpu_) gpu_->finish();
  else cpu_->finish();
}

bool FlowRunner::worksBesideHost() const {
  return gpu_ && context_->info().type != VK_PHYSICAL_DEVICE_TYPE_CPU;  // lavapipe is one
}

void FlowRunner::cancel() {
  if (gpu_) gpu_->cancel();
  else cpu_->cancel();
}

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

void parseSize(const std::string& text, const std::string& what, int& width, int& height) {
  const auto x = text.find('x');
  auto parse = [&](std::string_view part, int& value) {
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), value);
    return ec == std::errc() && end == part.data() + part.size() && value > 0;
  };
  if (x == std::string::npos || !parse(std::string_view(text).substr(0, x), width) ||
      !parse(std::string_view(text).substr(x + 1), height))
    throw InputError(what + " '" + text + "': expected WIDTHxHEIGHT with positive integers, e.g. 440x330");
  if (width > 16384 || height > 16384) throw InputError(what + " '" + text + "': at most 16384 on each side");
}

}  // namespace facsimile::app
