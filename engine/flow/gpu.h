// The GPU backend of Singh's flow: the stages of flow/cpu.h as Vulkan compute
// kernels (flow/gpu_stages.h), chained coarse to fine and submitted once per frame pair.
#pragma once

#include <memory>
#include <vector>

#include "core/image.h"
#include "flow/gpu_stages.h"
#include "flow/params.h"
#include "flow/types.h"
#include "gpu/buffer.h"
#include "gpu/submission.h"

namespace facsimile::gpu {
class Context;
}

namespace facsimile::flow::gpu {

class GpuFlow {
 public:
  GpuFlow(const ::facsimile::gpu::Context& context, const FlowParams& params);

  // Flow from gray1 to gray2 (0..255 grey, same size); fills `trace` if given.
  FlowField compute(const ImageF& gray1, const ImageF& gray2, FlowTrace* trace = nullptr);
  // The same into `result`, whose images are reused when they already have the
  // frame's size: a video loop then allocates (and page-faults) nothing per frame.
  void compute(const ImageF& gray1, const ImageF& gray2, FlowField& result, FlowTrace* trace = nullptr);

  // GPU time of the last compute() by stage, from device timestamps (valid = false
  // where the queue has none).
  [[nodiscard]] const StageTimes& lastTimes() const { return times_; }
  [[nodiscard]] const FlowParams& params() const { return params_; }

 private:
  struct Level {
    LevelSize size;
    Buffer gray1, gray2, bp1, bp2;
  };
  enum class Category { Transfer, Bandpass, Correlation, Propagation };

  void allocate(int width, int height);
  void mark(VkCommandBuffer cmd, Category category);

  const ::facsimile::gpu::Context* context_;
  FlowParams params_;
  const GpuStages& stages_;  // shared by every user of the device (Context::perDevice)
  ::facsimile::gpu::Submission submission_;
  std::unique_ptr<::facsimile::gpu::Timestamps> timestamps_;
  std::vector<Category> marks_;
  StageTimes times_;

  int width_ = 0, height_ = 0;
  std::vector<Level> levels_;
  Buffer upload_, readback_;
  Buffer lowpass_, warped_;
  Buffer ucc_, scc_, covariance_;
  Buffer flowA_, flowB_, flowC_;  // ping-pong for eq. 21 and the upsampled prior
};

// Each stage alone: upload the inputs, run one kernel, read back — for parity tests
// that feed both backends identical inputs stage by stage.
class StageRunner {
 public:
  explicit StageRunner(const ::facsimile::gpu::Context& context);
  ImageF bandpass(const ImageF& gray, const FlowParams& params);
  ImageF downsample(const ImageF& image);
  ImageF warp(const ImageF& src, const ImageF& flow);
  Correlation correlate(const ImageF& bp1, const ImageF& bp2, const ImageF* prior, const FlowParams& params);
  FlowField propagate(const Correlation& correlation, const FlowParams& params);
  ImageF upsample(const ImageF& coarseFlow, int width, int height);

 private:
  Buffer upload(const ImageF& image, const char* name);
  Buffer storage(size_t floats, const char* name);
  ImageF download(const Buffer& buffer, int width, int height, int channels);

  const ::facsimile::gpu::Context* context_;
  const GpuStages& stages_;
  ::facsimile::gpu::Submission submission_;
};

}  // namespace facsimile::flow::gpu
