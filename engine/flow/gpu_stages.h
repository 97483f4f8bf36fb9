// GpuStages — the flow stages as Vulkan compute kernels, one per shader
// (shaders/compute/flow_<stage>.comp), named as their CPU twins in flow/cpu.h.
// Each method only records into a command buffer: no allocation, no submit.
#pragma once

#include <vulkan/vulkan.h>

#include <array>
#include <initializer_list>
#include <map>
#include <set>
#include <memory>
#include <utility>

#include "flow/params.h"
#include "flow/pyramid.h"
#include "flow/roi.h"
#include "flow/strip_layout.h"
#include "gpu/kernel.h"

namespace facsimile::gpu {
class Buffer;
class Context;
}  // namespace facsimile::gpu

namespace facsimile::flow::gpu {

using Buffer = ::facsimile::gpu::Buffer;

// What a buffer the stages bind must allow: they write it as a storage buffer and
// read it as a texel buffer (gpu/kernel.h's Binding); it is filled and copied.
constexpr VkBufferUsageFlags kStageBufferUsage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT |
                                                 VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT |
                                                 VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;

class GpuStages {
 public:
  explicit GpuStages(const ::facsimile::gpu::Context& context);

  // Builds the kernels `params` needs now rather than on first record, and runs each
  // once on a small level: lavapipe compiles a pipeline's machine code on its first
  // dispatch (stage 1's took ~75 ms), which would otherwise land in a video's first
  // frames. Once per set of kernels; waits for the device.
  void prepare(const FlowParams& params) const;

  // BP = G*I - G*(G*I) in two dispatches, G*I kept in `lowpass` (L1), on the pixels
  // of `region` of a `size` level: `gray` and `lowpass` hold the whole level, `out`
  // the region alone (its rows one after the other). Each value is the whole level's
  // band-pass there: L1 is computed within the radius around the region, and the
  // taps clamp at the level's edges only.
  void bandpass(VkCommandBuffer cmd, const Buffer& gray, const Buffer& lowpass, const Buffer& out, LevelSize size,
                const Roi& region, const FlowParams& params) const;
  void downsample(VkCommandBuffer cmd, const Buffer& src, const Buffer& dst, LevelSize srcSize,
                  LevelSize dstSize) const;
  void warp(VkCommandBuffer cmd, const Buffer& src, const Buffer& flow, const Buffer& dst, LevelSize size) const;
  // The flow F → T from flows A → F and A → T of one size (cpu::flowBetween).
  void between(VkCommandBuffer cmd, const Buffer& toFrom, const Buffer& toTo, const Buffer& out,
               LevelSize size) const;
  // `prior` may be null (first pass at the coarsest level: no warp, no prior).
  void correlate(VkCommandBuffer cmd, const Buffer& bp1, const Buffer& bp2, const Buffer* prior, const Buffer& ucc,
                 const Buffer& scc, LevelSize size, const FlowParams& params) const;
  // params.iterations Jacobi steps of eq. 21 from U = Ucc (K = 0: U = Ucc, covariance
  // Scc + ε·I), up to kMaxFused per dispatch, ping-ponging between `a` and `b`; a
  // pyramid level's K is its levelParams()'. Returns the one that holds the result;
  // `covariance` gets the last step's.
  const Buffer& propagate(VkCommandBuffer cmd, const Buffer& ucc, const Buffer& scc, const Buffer& a,
                          const Buffer& b, const Buffer& covariance, LevelSize size,
                          const FlowParams& params) const;
  // `offsetX`, `offsetY`: where the fine level's (0, 0) falls in the coarse level,
  // in coarse pixels, less x/2 (flow/roi.h's level regions; 0 for whole levels).
  void upsample(VkCommandBuffer cmd, const Buffer& coarse, const Buffer& fine, LevelSize coarseSize,
                LevelSize fineSize, float offsetX = 0.0f, float offsetY = 0.0f) const;
  // upsample() into `fine`, then warp() of `src` by it into `warped`, in one dispatch
  // (a level's first warp); the same values as the two.
  void upsampleWarp(VkCommandBuffer cmd, const Buffer& coarse, const Buffer& fine, LevelSize coarseSize,
                    LevelSize fineSize, float offsetX, float offsetY, const Buffer& src, const Buffer& warped) const;
  // between() into `start`, then warp() of `src` by it into `warped`, in one
  // dispatch (a chained flow's first warp); the same values as the two.
  void betweenWarp(VkCommandBuffer cmd, const Buffer& toFrom, const Buffer& toTo, const Buffer& start,
                   const Buffer& src, const Buffer& warped, LevelSize size) const;

 private:
  // Stage 1 specialised on (n, N) so that its loops unroll; built on first use.
  const ::facsimile::gpu::Kernel& correlateKernel(int n, int search) const;
  // Band-pass specialised on its radius, likewise.
  const ::facsimile::gpu::Kernel& bandpassKernel(int radius) const;
  // Stage 2 specialised on the Jacobi steps one dispatch fuses (0..kMaxFused) and on
  // Table 1's centre weight (FlowParams::maskCentre).
  const ::facsimile::gpu::Kernel& propagateKernel(int steps, bool centre) const;
  [[nodiscard]] std::unique_ptr<::facsimile::gpu::Kernel> newBandpass(int radius) const;
  [[nodiscard]] std::unique_ptr<::facsimile::gpu::Kernel> newCorrelate(int n, int search) const;
  [[nodiscard]] std::unique_ptr<::facsimile::gpu::Kernel> newPropagate(int steps, bool centre) const;
  // The three kernels above for each of `levels`' parameters, those not made yet,
  // made at the same time on threads of their own.
  void makeKernels(std::initializer_list<FlowParams> levels) const;
  // A block stage's dispatch over a level (flow/strip_layout.h), within this device's
  // limits and, on lavapipe, balanced over its threads; `leadRows`: the stage's halo.
  [[nodiscard]] StripDispatch strips(int width, int height, int block, int maxRows, int minRows, int leadRows,
                                     int rowMultiple = 1) const;

  const ::facsimile::gpu::Context* context_;
  int hostThreads_ = 0;  // lavapipe's compute threads; 0 on a GPU (HostSplit)
  ::facsimile::gpu::Kernel downsample_;
  ::facsimile::gpu::Kernel warp_;
  ::facsimile::gpu::Kernel between_;
  ::facsimile::gpu::Kernel upsample_;
  ::facsimile::gpu::Kernel upsampleWarp_;
  ::facsimile::gpu::Kernel betweenWarp_;
  mutable std::map<std::pair<int, int>, std::unique_ptr<::facsimile::gpu::Kernel>> correlate_;
  mutable std::map<int, std::unique_ptr<::facsimile::gpu::Kernel>> bandpass_;
  mutable std::map<std::pair<int, bool>, std::unique_ptr<::facsimile::gpu::Kernel>> propagate_;
  // The parameters (n, N, radius, centre, iterations at the two kinds of level, a
  // chain's N and iterations, whether a level warps more than once) whose kernels
  // have run once.
  mutable std::set<std::array<int, 9>> warmed_;
};

}  // namespace facsimile::flow::gpu
