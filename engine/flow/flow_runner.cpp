#include "flow/flow_runner.h"

#include "flow/cpu.h"

namespace facsimile::flow {

FlowRunner::FlowRunner(Backend backend, const FlowParams& params, facsimile::gpu::Context* context,
                       const std::string& device)
    : params_(params) {
  if (backend == Backend::Gpu) {
    if (!context) {
      facsimile::gpu::ContextOptions options;
      options.device = device;
      ownContext_ = std::make_unique<facsimile::gpu::Context>(options);
      context = ownContext_.get();
    }
    context_ = context;
    gpu_.emplace(*context_, params);
  } else {
    cpu_.emplace(params);
  }
}

void FlowRunner::compute(const ImageF& a, const ImageF& b, FlowField& out) {
  if (gpu_) gpu_->compute(a, b, out);
  else out = cpu::computeFlow(a, b, params_);
}

void FlowRunner::load(int slot, const ImageF& gray) {
  if (gpu_) gpu_->load(slot, gray);
  else cpu_->load(slot, gray);
}

void FlowRunner::load(int slot, const ImageF& gray, const Roi& roi) {
  if (gpu_) gpu_->load(slot, gray, roi);
  else cpu_->load(slot, gray, roi);
}

void FlowRunner::reserve(int width, int height, int regionWidth, int regionHeight) {
  if (gpu_) gpu_->reserve(width, height, regionWidth, regionHeight);
}

void FlowRunner::compute(std::span<const FlowRequest> requests) {
  submit(requests);
  finish();
}

void FlowRunner::submit(std::span<const FlowRequest> requests) {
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

}  // namespace facsimile::flow
