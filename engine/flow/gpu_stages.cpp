#include "flow/gpu_stages.h"

#include <algorithm>
#include <exception>
#include <functional>
#include <future>
#include <vector>

#include "flow/shader_limits.h"
#include "flow/strip_layout.h"
#include "gpu/buffer.h"
#include "gpu/context.h"
#include "gpu/submission.h"

namespace facsimile::flow::gpu {

namespace vkg = ::facsimile::gpu;

namespace {
constexpr vkg::WorkgroupSize kGroup{shader::kGroupX, shader::kGroupY, 1};
constexpr vkg::WorkgroupSize kStrip{shader::kStripGroup, 1, 1};
// The stages read their inputs as texel buffers (gpu/kernel.h's Binding) and write
// storage buffers: a flow is R32G32, a covariance (xx, xy, yy, 0) R32G32B32A32.
constexpr vkg::Binding kGreyTexels = vkg::Binding::texels(VK_FORMAT_R32_SFLOAT);
constexpr vkg::Binding kFlowTexels = vkg::Binding::texels(VK_FORMAT_R32G32_SFLOAT);
constexpr vkg::Binding kCovarianceTexels = vkg::Binding::texels(VK_FORMAT_R32G32B32A32_SFLOAT);
constexpr vkg::Binding kWritten = vkg::Binding::storage();
using Bindings = std::vector<vkg::Binding>;
uint32_t u(int v) { return static_cast<uint32_t>(v); }

// The fewest rows a strip is cut to on a small level, against what a strip pays
// before its first row: the band-pass blurs 2r rows ahead, stage 1 loads its window
// and search (2(n+N) rows), stage 2 runs its fused steps kMaxFused rows ahead.
constexpr int kBandMinRows = 16;
constexpr int kDownsampleMinRows = 8;
constexpr int kCorrelateMinRows = 8;
constexpr int kPropagateMinRows = 8;

// flow_propagate.comp keeps each step's rows, and Ucc/Scc, in rings of three.
static_assert(shader::kMaxFused >= 1 && shader::kMaxFused <= 3, "flow_propagate.comp's rings hold 3 rows");

// How K Jacobi steps split into dispatches: kMaxFused each, the remainder last
// (K = 0: one pass-through dispatch, 0 steps).
std::vector<int> dispatchSteps(int iterations) {
  std::vector<int> steps;
  for (int done = 0; done < iterations; done += steps.back())
    steps.push_back(std::min(iterations - done, shader::kMaxFused));
  if (steps.empty()) steps.push_back(0);
  return steps;
}
}  // namespace

// The dispatches below build each kernel they record (correlateKernel and the others
// make theirs on first use): running them once on a small level is the whole of it.
void GpuStages::prepare(const FlowParams& params) const {
  // A one-level flow has no coarse level: its kernels are the full resolution's.
  const FlowParams fineAt = levelParams(params, 0), coarseAt = levelParams(params, params.levels > 1 ? 1 : 0);
  const FlowParams chained = levelParams(params, 0, true);
  const std::array<int, 9> key{params.n,          params.N,           params.radius, params.maskCentre ? 1 : 0,
                               fineAt.iterations, coarseAt.iterations, chained.N,     chained.iterations,
                               params.warps > 1 ? 1 : 0};
  if (warmed_.count(key)) return;
  makeKernels({fineAt, coarseAt, chained});
  // Not a power of two: llvmpipe compiles separate code for texel buffers whose
  // size is one, which a frame's never are.
  constexpr LevelSize fine{15, 13}, coarse{8, 7};
  constexpr size_t pixels = 15 * 13;
  auto buffer = [&](size_t channels, const char* name) {
    return Buffer(*context_, pixels * channels * sizeof(float), kStageBufferUsage, vkg::MemoryUse::Device, name);
  };
  const Buffer gray = buffer(1, "warm-up grey"), lowpass = buffer(1, "warm-up low-pass"),
               bandpassed = buffer(1, "warm-up band-pass"), small = buffer(1, "warm-up coarse level"),
               warped = buffer(1, "warm-up warped"), flowA = buffer(2, "warm-up flow a"),
               flowB = buffer(2, "warm-up flow b"), flowC = buffer(2, "warm-up flow c"), ucc = buffer(2, "warm-up ucc"),
               scc = buffer(4, "warm-up scc"), covariance = buffer(4, "warm-up covariance");
  vkg::Submission submission(*context_);
  VkCommandBuffer cmd = submission.begin();
  for (const Buffer* b : {&gray, &lowpass, &bandpassed, &small, &warped, &flowA, &flowB, &flowC, &ucc, &scc,
                          &covariance})
    vkCmdFillBuffer(cmd, b->handle(), 0, VK_WHOLE_SIZE, 0);
  vkg::transferToComputeBarrier(cmd);
  // What a flow records (GpuFlow::recordFlow): the pyramid, both stages at a coarse
  // and a fine level, the warps that start a level and a chain, the chain's own
  // stages, and the warp of a level's later passes.
  bandpass(cmd, gray, lowpass, bandpassed, fine, Roi{0, 0, fine.width, fine.height}, params);
  downsample(cmd, gray, small, fine, coarse);
  correlate(cmd, bandpassed, bandpassed, nullptr, ucc, scc, fine, params);
  propagate(cmd, ucc, scc, flowA, flowB, covariance, fine, coarseAt);
  upsampleWarp(cmd, flowC, flowA, coarse, fine, 0.0f, 0.0f, bandpassed, warped);
  correlate(cmd, bandpassed, warped, &flowA, ucc, scc, fine, params);
  propagate(cmd, ucc, scc, flowA, flowB, covariance, fine, fineAt);
  betweenWarp(cmd, flowA, flowB, flowC, bandpassed, warped, fine);
  correlate(cmd, bandpassed, warped, &flowC, ucc, scc, fine, chained);
  propagate(cmd, ucc, scc, flowA, flowB, covariance, fine, chained);
  if (params.warps > 1) warp(cmd, bandpassed, flowA, warped, fine);
  submission.submitAndWait();
  warmed_.insert(key);
}

GpuStages::GpuStages(const vkg::Context& context)
    : context_(&context),
      hostThreads_(context.info().isLavapipe() ? lavapipeThreads() : 0),
      downsample_(context, "flow_downsample.comp", Bindings{kGreyTexels, kWritten}, sizeof(shader::DownsamplePush),
                  kStrip),
      warp_(context, "flow_warp.comp", Bindings{kGreyTexels, kFlowTexels, kWritten}, sizeof(shader::WarpPush), kGroup),
      between_(context, "flow_between.comp", Bindings{kFlowTexels, kFlowTexels, kWritten}, sizeof(shader::WarpPush),
               kGroup),
      upsample_(context, "flow_upsample.comp", Bindings{kFlowTexels, kWritten}, sizeof(shader::UpsamplePush),
                kGroup),
      upsampleWarp_(context, "flow_upsample_warp.comp", Bindings{kFlowTexels, kGreyTexels, kWritten, kWritten},
                    sizeof(shader::UpsamplePush), kGroup),
      betweenWarp_(context, "flow_between_warp.comp",
                   Bindings{kFlowTexels, kFlowTexels, kGreyTexels, kWritten, kWritten}, sizeof(shader::WarpPush),
                   kGroup) {}

std::unique_ptr<vkg::Kernel> GpuStages::newBandpass(int radius) const {
  return std::make_unique<vkg::Kernel>(*context_, "flow_bandpass.comp", Bindings{kGreyTexels, kWritten, kGreyTexels},
                                       sizeof(shader::BandpassPush), kStrip, std::vector<int32_t>{radius});
}

std::unique_ptr<vkg::Kernel> GpuStages::newCorrelate(int n, int search) const {
  return std::make_unique<vkg::Kernel>(*context_, "flow_correlate.comp",
                                       Bindings{kGreyTexels, kGreyTexels, kFlowTexels, kWritten, kWritten},
                                       sizeof(shader::CorrelatePush), kStrip,
                                       std::vector<int32_t>{n, search, shader::correlateBlock(search)});
}

std::unique_ptr<vkg::Kernel> GpuStages::newPropagate(int steps, bool centre) const {
  return std::make_unique<vkg::Kernel>(*context_, "flow_propagate.comp",
                                       Bindings{kFlowTexels, kCovarianceTexels, kFlowTexels, kWritten, kWritten},
                                       sizeof(shader::PropagatePush), kStrip,
                                       std::vector<int32_t>{steps, centre ? 1 : 0});
}

// lavapipe compiles a pipeline's shader as it is made, and stage 1's unrolled search
// is most of a flow's set-up: made one after another, `flow A B`'s bandpass, two
// correlates and propagate took 5.4 s of its 5.9 on the 2-core machine (another job
// beside it), 4.0 of it the first correlate. Made side by side, the set-up is the longest of them. Creating
// pipelines on several threads at once is allowed (no pipeline cache is shared).
void GpuStages::makeKernels(std::initializer_list<FlowParams> levels) const {
  // Each missing kernel once: its slot is taken (operator[]) here, on this thread,
  // and filled by its own job, so no job touches the maps' structure.
  std::vector<std::pair<std::unique_ptr<vkg::Kernel>*, std::function<std::unique_ptr<vkg::Kernel>()>>> jobs;
  auto want = [&](std::unique_ptr<vkg::Kernel>& slot, std::function<std::unique_ptr<vkg::Kernel>()> make) {
    const bool queued = std::any_of(jobs.begin(), jobs.end(), [&](const auto& job) { return job.first == &slot; });
    if (!slot && !queued) jobs.emplace_back(&slot, std::move(make));
  };
  for (const FlowParams& p : levels) {
    want(bandpass_[p.radius], [this, r = p.radius] { return newBandpass(r); });
    want(correlate_[{p.n, p.N}], [this, n = p.n, search = p.N] { return newCorrelate(n, search); });
    for (int steps : dispatchSteps(p.iterations))
      want(propagate_[{steps, p.maskCentre}], [this, steps, centre = p.maskCentre] { return newPropagate(steps, centre); });
  }
  std::vector<std::future<std::unique_ptr<vkg::Kernel>>> made;
  for (auto& job : jobs) made.push_back(std::async(std::launch::async, job.second));
  // Every job waited for before any failure is passed on: they write into the maps.
  std::exception_ptr failure;
  for (size_t i = 0; i < jobs.size(); ++i) {
    try {
      *jobs[i].first = made[i].get();
    } catch (...) {
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
}

const vkg::Kernel& GpuStages::bandpassKernel(int radius) const {
  auto& kernel = bandpass_[radius];
  if (!kernel) kernel = newBandpass(radius);
  return *kernel;
}

const vkg::Kernel& GpuStages::correlateKernel(int n, int search) const {
  auto& kernel = correlate_[{n, search}];
  if (!kernel) kernel = newCorrelate(n, search);
  return *kernel;
}

const vkg::Kernel& GpuStages::propagateKernel(int steps, bool centre) const {
  auto& kernel = propagate_[{steps, centre}];
  if (!kernel) kernel = newPropagate(steps, centre);
  return *kernel;
}

StripDispatch GpuStages::strips(int width, int height, int block, int maxRows, int minRows, int leadRows,
                                int rowMultiple) const {
  return planStrips(width, height, block, maxRows, minRows, context_->limits().maxComputeWorkGroupCount[0],
                    rowMultiple, HostSplit{hostThreads_, leadRows});
}

void GpuStages::bandpass(VkCommandBuffer cmd, const Buffer& gray, const Buffer& lowpass, const Buffer& out,
                         LevelSize size, const Roi& region, const FlowParams& params) const {
  shader::BandpassPush push{};
  push.width = size.width;
  push.height = size.height;
  const auto weights = gaussianWeights(params);
  std::copy(weights.begin(), weights.end(), push.weights);
  const auto& kernel = bandpassKernel(params.radius);
  auto pass = [&](const Roi& pixels, const Buffer& src, const Buffer& dst, bool subtract) {
    const StripDispatch d =
        strips(pixels.width, pixels.height, shader::kBandBlock, shader::kBandRows, kBandMinRows, 2 * params.radius);
    push.strips = d.layout;
    push.regionX = pixels.x;
    push.regionY = pixels.y;
    push.regionWidth = pixels.width;
    push.regionHeight = pixels.height;
    push.dstIsRegion = subtract ? 1 : 0;
    push.subtract = subtract ? 1 : 0;
    kernel.dispatch(cmd, {&src, &dst, &src}, push, d.threadsX, d.threadsY);  // the first pass reads no minuend
    vkg::computeBarrier(cmd);
  };
  // L1 = G*I wherever BP = L1 - G*L1 reads it: the region grown by the radius.
  const int r = params.radius;
  const int x0 = std::max(region.x - r, 0), y0 = std::max(region.y - r, 0);
  const int x1 = std::min(region.x + region.width + r, size.width);
  const int y1 = std::min(region.y + region.height + r, size.height);
  pass({x0, y0, x1 - x0, y1 - y0}, gray, lowpass, false);
  pass(region, lowpass, out, true);  // L1 is also the minuend
}

void GpuStages::downsample(VkCommandBuffer cmd, const Buffer& src, const Buffer& dst, LevelSize srcSize,
                           LevelSize dstSize) const {
  // Each output row reads two source rows, and a strip's first three more.
  const StripDispatch d = strips(dstSize.width, dstSize.height, shader::kDownsampleBlock, shader::kDownsampleRows,
                                 kDownsampleMinRows, 2);
  const shader::DownsamplePush push{d.layout, srcSize.width, srcSize.height, dstSize.width, dstSize.height};
  downsample_.dispatch(cmd, {&src, &dst}, push, d.threadsX, d.threadsY);
  vkg::computeBarrier(cmd);
}

void GpuStages::warp(VkCommandBuffer cmd, const Buffer& src, const Buffer& flow, const Buffer& dst,
                     LevelSize size) const {
  const shader::WarpPush push{size.width, size.height};
  warp_.dispatch(cmd, {&src, &flow, &dst}, push, u(size.width), u(size.height));
  vkg::computeBarrier(cmd);
}

void GpuStages::between(VkCommandBuffer cmd, const Buffer& toFrom, const Buffer& toTo, const Buffer& out,
                        LevelSize size) const {
  const shader::WarpPush push{size.width, size.height};
  between_.dispatch(cmd, {&toFrom, &toTo, &out}, push, u(size.width), u(size.height));
  vkg::computeBarrier(cmd);
}

void GpuStages::correlate(VkCommandBuffer cmd, const Buffer& bp1, const Buffer& bp2, const Buffer* prior,
                          const Buffer& ucc, const Buffer& scc, LevelSize size, const FlowParams& params) const {
  shader::CorrelatePush push{};
  push.width = size.width;
  push.height = size.height;
  push.response = params.response == Response::Fixed   ? shader::kResponseFixed
                  : params.response == Response::Singh ? shader::kResponseSingh
                                                       : shader::kResponseRelative;
  push.k = params.k;
  push.kappa = params.kappa;
  push.noiseEnergy = noiseEnergy(params);
  push.hasPrior = prior ? 1 : 0;
  // With no prior the binding still needs a buffer; the shader does not read it.
  // Stage 1 computes rows in pairs 2i, 2i+1: strips start on even rows.
  const StripDispatch d = strips(size.width, size.height, shader::correlateBlock(params.N), shader::kCorrelateRows,
                                 kCorrelateMinRows, 2 * (params.n + params.N), 2);
  push.strips = d.layout;
  correlateKernel(params.n, params.N)
      .dispatch(cmd, {&bp1, &bp2, prior ? prior : &ucc, &ucc, &scc}, push, d.threadsX, d.threadsY);
  vkg::computeBarrier(cmd);
}

const Buffer& GpuStages::propagate(VkCommandBuffer cmd, const Buffer& ucc, const Buffer& scc, const Buffer& a,
                                  const Buffer& b, const Buffer& covariance, LevelSize size,
                                  const FlowParams& params) const {
  shader::PropagatePush push{};
  push.width = size.width;
  push.height = size.height;
  push.eps = params.eps;
  push.maskScale = propagationScale(params);
  // The sweep starts kMaxFused rows above the strip and ends as many below it.
  const StripDispatch d = strips(size.width, size.height, shader::kPropagateBlock, shader::kPropagateRows,
                                 kPropagateMinRows, 2 * shader::kMaxFused);
  push.strips = d.layout;
  auto dispatch = [&](int steps, const Buffer& current, const Buffer& next, bool last) {
    push.writeCovariance = last ? 1 : 0;
    propagateKernel(steps, params.maskCentre)
        .dispatch(cmd, {&ucc, &scc, &current, &next, &covariance}, push, d.threadsX, d.threadsY);
    vkg::computeBarrier(cmd);
  };
  // Jacobi: U^{k+1} from U^k (DESIGN §1), from U^0 = Ucc.
  const std::vector<int> chunks = dispatchSteps(params.iterations);
  const Buffer* current = &ucc;
  for (size_t i = 0; i < chunks.size(); ++i) {
    const Buffer* next = current == &a ? &b : &a;
    dispatch(chunks[i], *current, *next, i + 1 == chunks.size());
    current = next;
  }
  return *current;
}

void GpuStages::upsample(VkCommandBuffer cmd, const Buffer& coarse, const Buffer& fine, LevelSize coarseSize,
                         LevelSize fineSize, float offsetX, float offsetY) const {
  const shader::UpsamplePush push{coarseSize.width, coarseSize.height, fineSize.width, fineSize.height, offsetX,
                                  offsetY};
  upsample_.dispatch(cmd, {&coarse, &fine}, push, u(fineSize.width), u(fineSize.height));
  vkg::computeBarrier(cmd);
}

void GpuStages::upsampleWarp(VkCommandBuffer cmd, const Buffer& coarse, const Buffer& fine, LevelSize coarseSize,
                             LevelSize fineSize, float offsetX, float offsetY, const Buffer& src,
                             const Buffer& warped) const {
  const shader::UpsamplePush push{coarseSize.width, coarseSize.height, fineSize.width, fineSize.height, offsetX,
                                  offsetY};
  upsampleWarp_.dispatch(cmd, {&coarse, &src, &fine, &warped}, push, u(fineSize.width), u(fineSize.height));
  vkg::computeBarrier(cmd);
}

void GpuStages::betweenWarp(VkCommandBuffer cmd, const Buffer& toFrom, const Buffer& toTo, const Buffer& start,
                            const Buffer& src, const Buffer& warped, LevelSize size) const {
  const shader::WarpPush push{size.width, size.height};
  betweenWarp_.dispatch(cmd, {&toFrom, &toTo, &src, &start, &warped}, push, u(size.width), u(size.height));
  vkg::computeBarrier(cmd);
}

}  // namespace facsimile::flow::gpu
