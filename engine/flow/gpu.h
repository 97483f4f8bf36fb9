// The GPU backend of Singh's flow: the stages of flow/cpu.h as Vulkan compute
// kernels (flow/gpu_stages.h), chained coarse to fine and submitted once per call —
// one frame pair, or several flows between frames kept in slots (flow/types.h),
// as flow::cpu::CpuFlow does on the CPU.
#pragma once

#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "core/image.h"
#include "flow/gpu_stages.h"
#include "flow/params.h"
#include "flow/request_check.h"
#include "flow/roi.h"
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
  ~GpuFlow();  // waits for a submission still in flight: it uses the buffers
  GpuFlow(const GpuFlow&) = delete;
  GpuFlow& operator=(const GpuFlow&) = delete;

  // Flow from gray1 to gray2 (0..255 grey, same size); fills `trace` if given.
  FlowField compute(const ImageF& gray1, const ImageF& gray2, FlowTrace* trace = nullptr);
  // The same into `result`, whose images are reused when they already have the
  // frame's size: a video loop then allocates (and page-faults) nothing per frame.
  void compute(const ImageF& gray1, const ImageF& gray2, FlowField& result, FlowTrace* trace = nullptr);

  // Frames kept on the device (flow/types.h, kFlowSlots): load() puts `gray` (the
  // whole frame, or the crop `roi` of it, flow/roi.h) into a slot; its pyramid and
  // band-passes are built by the next compute(requests), in the same submission as
  // its flows, and stay there until the slot is loaded again. Throws InputError for
  // a frame or region the flow cannot work on, Error for a slot out of range.
  void load(int slot, const ImageF& gray);
  void load(int slot, const ImageF& gray, const Roi& roi);
  // Makes, before the first load(), the buffers that flows between width×height
  // frames use — each slot's levels and upload, the stages' scratch — and, given a
  // region size (0×0: not known yet), those of flows on such regions: the levels'
  // crops, the chains, two requests' readback. Then clears them on the device once.
  // On lavapipe device memory is host memory that the first write maps page by
  // page, and a video's first frames otherwise pay that, and the allocations, in
  // their flows. Slots already loaded keep their buffers.
  void reserve(int width, int height, int regionWidth, int regionHeight);
  // Every request's flow, one after the other in one submission. Both slots of a
  // request must hold frames of one size loaded with the same region; requests are
  // chained and kept as FlowRequest says. Throws Error for an empty slot, slots that
  // do not match, or a chain without its kept flow.
  void compute(std::span<const FlowRequest> requests);
  // compute(requests) in two halves: submit() checks and records the requests and
  // hands them to the device; finish() waits for it and fills the requests'
  // outputs (which must live until then), and does nothing with nothing submitted.
  // In between the caller works beside the device; load() and submit() throw Error.
  void submit(std::span<const FlowRequest> requests);
  void finish();
  // Withdraws what submit() handed over (a flow computed ahead that turned out not
  // to be wanted): waits for the device, as a submission cannot be stopped, and
  // fills nothing. The flow kept before it (FlowRequest::keep) is still the one
  // kept, whatever the requests said; the slots loaded for it keep their pyramids.
  void cancel();

  // Device timestamps between the stages of the computes submitted from now on, for
  // lastTimes(); off until asked for. They are not free on lavapipe: each one is a
  // query that the next barrier waits on while its rasterizer threads run a scene
  // for it, about 1 ms of a tracked frame's 18 (bench flow, "track's way", with
  // and without them), so only the benchmark asks for them.
  void setStageTiming(bool on);
  // GPU time of the last compute() by stage (valid = false unless it was submitted
  // with stage timing on, on a queue that has timestamps); for compute(requests),
  // of all its loads and flows.
  [[nodiscard]] const StageTimes& lastTimes() const { return times_; }
  [[nodiscard]] const FlowParams& params() const { return params_; }

 private:
  // One pyramid level of a loaded frame: the whole level's grey, and the band-pass
  // of its region (levelRoi: a crop, or all of it), the rows of the region only.
  struct Level {
    LevelSize whole{0, 0};
    Roi crop;
    Buffer gray, bandpass;
    size_t grayCapacity = 0, bandpassCapacity = 0;  // floats the buffers hold
    [[nodiscard]] LevelSize size() const { return {crop.width, crop.height}; }
  };
  // One loaded frame: its band-passed pyramid, every level.
  struct Slot {
    bool loaded = false;
    bool pending = false;  // uploaded, pyramid not built yet
    int frameWidth = 0, frameHeight = 0;
    Roi roi;
    std::vector<Level> levels;
    Buffer upload;
  };
  enum class Category { Transfer, Bandpass, Warp, Correlation, Propagation };

  Slot& slotAt(int slot);
  void loadInto(Slot& slot, const ImageF& gray, const Roi& roi);
  // submit() on any slots, the pair's own two included.
  void record(std::span<const FlowRequest> requests);
  // A level's buffers for `pixels` (its band-pass for a region of `regionPixels`),
  // and a slot's upload buffer for `bytes` (true when it was made): grown, never shrunk.
  void growLevel(Level& level, size_t pixels, size_t regionPixels);
  bool growUpload(Slot& slot, VkDeviceSize bytes);
  void ensureScratch(size_t pixels);
  void ensureReadback(size_t floats);
  void recordPyramid(VkCommandBuffer cmd, Slot& slot);
  // Records one request's coarse-to-fine flow, or, `chained`, its full-resolution
  // level only, from the flow between the kept one and this call's via → to
  // (FlowRequest::via); returns the buffer holding the flow.
  const Buffer& recordFlow(VkCommandBuffer cmd, const Slot& from, const Slot& to, bool chained);
  // The chains' buffers for flows of `pixels` pixels (the kept one never moves).
  void ensureChain(size_t pixels);
  void mark(VkCommandBuffer cmd, Category category);
  void collectTimes();

  const ::facsimile::gpu::Context* context_;
  FlowParams params_;
  const GpuStages& stages_;  // shared by every user of the device (Context::perDevice)
  ::facsimile::gpu::Submission submission_;
  std::unique_ptr<::facsimile::gpu::Timestamps> timestamps_;  // made by setStageTiming(true)
  bool stageTiming_ = false;  // asked for, and timestamps_ made
  std::vector<Category> marks_;  // of the submission in flight or last finished
  StageTimes times_;

  // kFlowSlots for the caller, then two for compute(gray1, gray2).
  std::vector<Slot> slots_;
  size_t scratchPixels_ = 0, readbackFloats_ = 0;
  Buffer readback_;
  Buffer lowpass_, warped_;
  Buffer ucc_, scc_, covariance_;
  Buffer flowA_, flowB_, flowC_;  // ping-pong for eq. 21 and the upsampled prior
  // Chaining (FlowRequest::via, keep), on the region's pixels: the kept flow and the
  // next one, the flow a chain goes via, and the composition a chained flow starts from.
  KeptFlow kept_;
  Buffer keptFlow_, nextKept_, chainStep_, chainStart_;
  std::vector<FlowRequest> submitted_;  // until finish()
  std::vector<VkDeviceSize> offsets_;   // of each submitted request's readback
  FlowField cropped_;  // a region's flow before it is placed into the full frame
};

// Each stage alone: upload the inputs, run one kernel, read back — for parity tests
// that feed both backends identical inputs stage by stage.
class StageRunner {
 public:
  explicit StageRunner(const ::facsimile::gpu::Context& context);
  ImageF bandpass(const ImageF& gray, const FlowParams& params);
  // The band-pass of `region` alone, as the flow builds a cropped level's.
  ImageF bandpass(const ImageF& gray, const Roi& region, const FlowParams& params);
  ImageF downsample(const ImageF& image);
  ImageF warp(const ImageF& src, const ImageF& flow);
  Correlation correlate(const ImageF& bp1, const ImageF& bp2, const ImageF* prior, const FlowParams& params);
  FlowField propagate(const Correlation& correlation, const FlowParams& params);
  ImageF upsample(const ImageF& coarseFlow, int width, int height);
  ImageF between(const ImageF& toFrom, const ImageF& toTo);
  // The fused kernels a flow starts its levels with: the flow (upsampled from
  // `coarseFlow` to src's size, or between two flows of src's size) and src warped by it.
  std::pair<ImageF, ImageF> upsampleWarp(const ImageF& coarseFlow, const ImageF& src, float offsetX = 0.0f,
                                         float offsetY = 0.0f);
  std::pair<ImageF, ImageF> betweenWarp(const ImageF& toFrom, const ImageF& toTo, const ImageF& src);

 private:
  Buffer upload(const ImageF& image, const char* name);
  Buffer storage(size_t floats, const char* name);
  ImageF download(const Buffer& buffer, int width, int height, int channels);

  const ::facsimile::gpu::Context* context_;
  const GpuStages& stages_;
  ::facsimile::gpu::Submission submission_;
};

}  // namespace facsimile::flow::gpu
