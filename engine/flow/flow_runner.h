// The flow by a backend chosen once: the Vulkan compute shaders (flow/gpu.h) or the
// CPU reference of the same stages (flow/cpu_flow.h), behind one interface, for the
// tracker (track/track_flows.h) and the commands that compute flows.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>

#include "flow/cpu_flow.h"
#include "flow/gpu.h"
#include "flow/params.h"
#include "gpu/context.h"

namespace facsimile::flow {

enum class Backend { Gpu, Cpu };

// Flow by the chosen backend: the GPU's context and buffers are made once and
// reused for every pair (a video's frames). Both backends keep frames in slots
// (flow/types.h): load() once per frame, then compute() every flow between loaded
// frames in one call, each frame's band-passed pyramid built once.
class FlowRunner {
 public:
  // On `context` when given (it must outlive the runner): the device's compiled
  // kernels (flow::gpu::GpuStages, made once per context) then serve every runner
  // on it. llvmpipe takes 2-3 s to compile stage 1, so a command that tracks
  // several inputs makes one context for them all. Without one the runner makes
  // its own, on `device` (gpu::ContextOptions::device: a name or index, empty for
  // the default choice).
  FlowRunner(Backend backend, const FlowParams& params, facsimile::gpu::Context* context = nullptr,
             const std::string& device = "");
  // One pair, nothing kept (the slots are left as they are).
  void compute(const ImageF& a, const ImageF& b, FlowField& out);

  // GpuFlow::load / CpuFlow::load: the frame, or its crop `roi`, into a slot.
  void load(int slot, const ImageF& gray);
  void load(int slot, const ImageF& gray, const Roi& roi);
  // GpuFlow::reserve: the device's buffers made and touched before the first frame.
  // The CPU backend has nothing to prepare: its images are made as it goes.
  void reserve(int width, int height, int regionWidth, int regionHeight);
  // GpuFlow::compute(requests) / CpuFlow::compute(requests), and its two halves.
  void compute(std::span<const FlowRequest> requests);
  void submit(std::span<const FlowRequest> requests);
  void finish();
  void cancel();
  // Whether the flows run beside the caller's own work: on a device of their own (a
  // GPU), not on the cores that work needs (the CPU backend, or a CPU device such
  // as lavapipe).
  [[nodiscard]] bool worksBesideHost() const;
  [[nodiscard]] const FlowParams& params() const { return params_; }

 private:
  FlowParams params_;
  std::unique_ptr<facsimile::gpu::Context> ownContext_;
  const facsimile::gpu::Context* context_ = nullptr;
  std::optional<gpu::GpuFlow> gpu_;
  std::optional<cpu::CpuFlow> cpu_;
};

}  // namespace facsimile::flow
