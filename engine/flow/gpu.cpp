// GPU backend of Singh's two-stage flow (paper §4.2, eq. 12-21): the stages of
// flow/cpu.cpp in the same order, recorded into one command buffer per frame pair.
#include "flow/gpu.h"

#include <cstring>

#include "flow/pyramid.h"
#include "gpu/check.h"
#include "gpu/context.h"

namespace facsimile::flow::gpu {

namespace vkg = ::facsimile::gpu;

namespace {

constexpr VkBufferUsageFlags kStorage =
    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;

Buffer makeStorage(const vkg::Context& context, size_t floats, const char* name) {
  return Buffer(context, floats * sizeof(float), kStorage, vkg::MemoryUse::Device, name);
}

void copy(VkCommandBuffer cmd, const Buffer& src, VkDeviceSize srcOffset, const Buffer& dst, VkDeviceSize dstOffset,
          VkDeviceSize bytes) {
  const VkBufferCopy region{srcOffset, dstOffset, bytes};
  vkCmdCopyBuffer(cmd, src.handle(), dst.handle(), 1, &region);
}

}  // namespace

GpuFlow::GpuFlow(const vkg::Context& context, const FlowParams& params)
    : context_(&context), params_(params), stages_(context.perDevice<GpuStages>()), submission_(context) {
  validate(params_);
  stages_.prepare(params_);
  if (vkg::Timestamps::supported(context)) timestamps_ = std::make_unique<vkg::Timestamps>(context, 512);
}

void GpuFlow::allocate(int width, int height) {
  if (width == width_ && height == height_) return;
  const size_t pixels = static_cast<size_t>(width) * height;
  levels_.clear();
  for (const LevelSize size : pyramidSizes(width, height, params_.levels)) {
    const size_t n = static_cast<size_t>(size.width) * size.height;
    levels_.push_back({size, makeStorage(*context_, n, "gray1"), makeStorage(*context_, n, "gray2"),
                       makeStorage(*context_, n, "bandpass1"), makeStorage(*context_, n, "bandpass2")});
  }
  // Readback holds flow (2) + covariance + trace: bp1, bp2 (1 each), ucc (2), scc.
  upload_ = Buffer(*context_, 2 * pixels * sizeof(float), VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vkg::MemoryUse::Upload,
                   "flow upload");
  readback_ = Buffer(*context_, (6 + 2 * kCovarianceChannels) * pixels * sizeof(float), VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                     vkg::MemoryUse::Readback, "flow readback");
  lowpass_ = makeStorage(*context_, pixels, "lowpass L1");
  warped_ = makeStorage(*context_, pixels, "warped bandpass2");
  ucc_ = makeStorage(*context_, 2 * pixels, "Ucc");
  scc_ = makeStorage(*context_, kCovarianceChannels * pixels, "Scc");
  covariance_ = makeStorage(*context_, kCovarianceChannels * pixels, "covariance");
  flowA_ = makeStorage(*context_, 2 * pixels, "flow A");
  flowB_ = makeStorage(*context_, 2 * pixels, "flow B");
  flowC_ = makeStorage(*context_, 2 * pixels, "flow C");
  width_ = width;
  height_ = height;
}

void GpuFlow::mark(VkCommandBuffer cmd, Category category) {
  if (!timestamps_) return;
  timestamps_->mark(cmd, static_cast<uint32_t>(marks_.size()));
  marks_.push_back(category);
}

FlowField GpuFlow::compute(const ImageF& gray1, const ImageF& gray2, FlowTrace* trace) {
  FlowField result;
  compute(gray1, gray2, result, trace);
  return result;
}

void GpuFlow::compute(const ImageF& gray1, const ImageF& gray2, FlowField& result, FlowTrace* trace) {
  checkFramePair(gray1, gray2, params_);
  allocate(gray1.width, gray1.height);
  const size_t pixels = gray1.pixels();
  const VkDeviceSize plane = pixels * sizeof(float);
  upload_.write(gray1.data.data(), plane, 0);
  upload_.write(gray2.data.data(), plane, plane);

  VkCommandBuffer cmd = submission_.begin();
  marks_.clear();
  if (timestamps_) timestamps_->reset(cmd);
  mark(cmd, Category::Transfer);
  copy(cmd, upload_, 0, levels_[0].gray1, 0, plane);
  copy(cmd, upload_, plane, levels_[0].gray2, 0, plane);
  vkg::transferToComputeBarrier(cmd);
  mark(cmd, Category::Transfer);

  // Pyramid and band-pass of both frames, every level.
  for (size_t l = 0; l < levels_.size(); ++l) {
    Level& level = levels_[l];
    if (l > 0) {
      stages_.downsample(cmd, levels_[l - 1].gray1, level.gray1, levels_[l - 1].size, level.size);
      stages_.downsample(cmd, levels_[l - 1].gray2, level.gray2, levels_[l - 1].size, level.size);
    }
    stages_.bandpass(cmd, level.gray1, lowpass_, level.bp1, level.size, params_);
    stages_.bandpass(cmd, level.gray2, lowpass_, level.bp2, level.size, params_);
  }
  mark(cmd, Category::Bandpass);

  // Coarse to fine, as flow::cpu::computeFlow.
  const Buffer* flow = nullptr;
  for (int l = params_.levels - 1; l >= 0; --l) {
    const Level& level = levels_[l];
    if (flow) {
      stages_.upsample(cmd, *flow, flowC_, levels_[l + 1].size, level.size);
      flow = &flowC_;
      mark(cmd, Category::Propagation);
    }
    for (int pass = 0; pass < params_.warps; ++pass) {
      if (!flow) {
        stages_.correlate(cmd, level.bp1, level.bp2, nullptr, ucc_, scc_, level.size, params_);
      } else {
        stages_.warp(cmd, level.bp2, *flow, warped_, level.size);
        stages_.correlate(cmd, level.bp1, warped_, flow, ucc_, scc_, level.size, params_);
      }
      mark(cmd, Category::Correlation);
      flow = &stages_.propagate(cmd, ucc_, scc_, flowA_, flowB_, covariance_, level.size, params_,
                                 iterationsAt(params_, l));
      mark(cmd, Category::Propagation);
    }
  }

  // Readback: flow, covariance and (for parity checks) the full-resolution trace,
  // packed one after the other (offsets in planes of one float per pixel).
  constexpr VkDeviceSize kC = kCovarianceChannels;
  const VkDeviceSize covarianceAt = 2, bandpass1At = covarianceAt + kC, bandpass2At = bandpass1At + 1,
                     uccAt = bandpass2At + 1, sccAt = uccAt + 2;
  vkg::computeToTransferBarrier(cmd);
  copy(cmd, *flow, 0, readback_, 0, 2 * plane);
  copy(cmd, covariance_, 0, readback_, covarianceAt * plane, kC * plane);
  if (trace) {
    copy(cmd, levels_[0].bp1, 0, readback_, bandpass1At * plane, plane);
    copy(cmd, levels_[0].bp2, 0, readback_, bandpass2At * plane, plane);
    copy(cmd, ucc_, 0, readback_, uccAt * plane, 2 * plane);
    copy(cmd, scc_, 0, readback_, sccAt * plane, kC * plane);
  }
  vkg::transferToHostBarrier(cmd);
  mark(cmd, Category::Transfer);
  submission_.submitAndWait();

  const int w = gray1.width, h = gray1.height;
  auto reuse = [&](ImageF& image, int channels) {
    if (image.width != w || image.height != h || image.channels != channels) image = ImageF(w, h, channels);
  };
  reuse(result.flow, 2);
  reuse(result.covariance, kCovarianceChannels);
  readback_.read(result.flow.data.data(), 2 * plane, 0);
  readback_.read(result.covariance.data.data(), kC * plane, covarianceAt * plane);
  if (trace) {
    *trace = {ImageF(w, h, 1), ImageF(w, h, 1), {ImageF(w, h, 2), ImageF(w, h, kCovarianceChannels)}};
    readback_.read(trace->bandpass1.data.data(), plane, bandpass1At * plane);
    readback_.read(trace->bandpass2.data.data(), plane, bandpass2At * plane);
    readback_.read(trace->correlation.ucc.data.data(), 2 * plane, uccAt * plane);
    readback_.read(trace->correlation.scc.data.data(), kC * plane, sccAt * plane);
  }

  times_ = {};
  if (timestamps_ && marks_.size() > 1) {
    const auto intervals = timestamps_->intervalsMs(static_cast<uint32_t>(marks_.size()));
    for (size_t i = 0; i < intervals.size(); ++i) {
      switch (marks_[i + 1]) {
        case Category::Transfer: times_.transfer += intervals[i]; break;
        case Category::Bandpass: times_.bandpass += intervals[i]; break;
        case Category::Correlation: times_.correlation += intervals[i]; break;
        case Category::Propagation: times_.propagation += intervals[i]; break;
      }
    }
    times_.valid = true;
  }
}

// --- StageRunner -------------------------------------------------------------------

StageRunner::StageRunner(const vkg::Context& context)
    : context_(&context), stages_(context.perDevice<GpuStages>()), submission_(context) {}

Buffer StageRunner::storage(size_t floats, const char* name) { return makeStorage(*context_, floats, name); }

Buffer StageRunner::upload(const ImageF& image, const char* name) {
  Buffer staging(*context_, image.bytes(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vkg::MemoryUse::Upload, "staging");
  staging.write(image.data.data(), image.bytes());
  Buffer buffer = storage(image.data.size(), name);
  VkCommandBuffer cmd = submission_.begin();
  copy(cmd, staging, 0, buffer, 0, image.bytes());
  submission_.submitAndWait();
  return buffer;
}

ImageF StageRunner::download(const Buffer& buffer, int width, int height, int channels) {
  ImageF image(width, height, channels);
  Buffer staging(*context_, image.bytes(), VK_BUFFER_USAGE_TRANSFER_DST_BIT, vkg::MemoryUse::Readback, "readback");
  VkCommandBuffer cmd = submission_.begin();
  vkg::computeToTransferBarrier(cmd);
  copy(cmd, buffer, 0, staging, 0, image.bytes());
  vkg::transferToHostBarrier(cmd);
  submission_.submitAndWait();
  staging.read(image.data.data(), image.bytes());
  return image;
}

ImageF StageRunner::bandpass(const ImageF& gray, const FlowParams& params) {
  const Buffer in = upload(gray, "gray");
  const Buffer lowpass = storage(gray.pixels(), "lowpass");
  const Buffer out = storage(gray.pixels(), "bandpass");
  VkCommandBuffer cmd = submission_.begin();
  vkg::transferToComputeBarrier(cmd);
  stages_.bandpass(cmd, in, lowpass, out, {gray.width, gray.height}, params);
  submission_.submitAndWait();
  return download(out, gray.width, gray.height, 1);
}

ImageF StageRunner::downsample(const ImageF& image) {
  const LevelSize src{image.width, image.height}, dst{(image.width + 1) / 2, (image.height + 1) / 2};
  const Buffer in = upload(image, "image");
  const Buffer out = storage(static_cast<size_t>(dst.width) * dst.height, "downsampled");
  VkCommandBuffer cmd = submission_.begin();
  vkg::transferToComputeBarrier(cmd);
  stages_.downsample(cmd, in, out, src, dst);
  submission_.submitAndWait();
  return download(out, dst.width, dst.height, 1);
}

ImageF StageRunner::warp(const ImageF& src, const ImageF& flow) {
  const Buffer in = upload(src, "src"), f = upload(flow, "flow");
  const Buffer out = storage(src.pixels(), "warped");
  VkCommandBuffer cmd = submission_.begin();
  vkg::transferToComputeBarrier(cmd);
  stages_.warp(cmd, in, f, out, {src.width, src.height});
  submission_.submitAndWait();
  return download(out, src.width, src.height, 1);
}

Correlation StageRunner::correlate(const ImageF& bp1, const ImageF& bp2, const ImageF* prior,
                                   const FlowParams& params) {
  const Buffer a = upload(bp1, "bp1"), b = upload(bp2, "bp2");
  const Buffer p = prior ? upload(*prior, "prior") : Buffer();
  const Buffer ucc = storage(2 * bp1.pixels(), "Ucc"), scc = storage(kCovarianceChannels * bp1.pixels(), "Scc");
  VkCommandBuffer cmd = submission_.begin();
  vkg::transferToComputeBarrier(cmd);
  stages_.correlate(cmd, a, b, prior ? &p : nullptr, ucc, scc, {bp1.width, bp1.height}, params);
  submission_.submitAndWait();
  return {download(ucc, bp1.width, bp1.height, 2), download(scc, bp1.width, bp1.height, kCovarianceChannels)};
}

FlowField StageRunner::propagate(const Correlation& correlation, const FlowParams& params) {
  const int w = correlation.ucc.width, h = correlation.ucc.height;
  const Buffer ucc = upload(correlation.ucc, "Ucc"), scc = upload(correlation.scc, "Scc");
  const Buffer a = storage(2 * correlation.ucc.pixels(), "flow A"), b = storage(2 * correlation.ucc.pixels(), "flow B");
  const Buffer cov = storage(kCovarianceChannels * correlation.ucc.pixels(), "covariance");
  VkCommandBuffer cmd = submission_.begin();
  vkg::transferToComputeBarrier(cmd);
  const Buffer* current = &stages_.propagate(cmd, ucc, scc, a, b, cov, {w, h}, params, params.iterations);
  submission_.submitAndWait();
  return {download(*current, w, h, 2), download(cov, w, h, kCovarianceChannels)};
}

ImageF StageRunner::upsample(const ImageF& coarseFlow, int width, int height) {
  const Buffer in = upload(coarseFlow, "coarse flow");
  const Buffer out = storage(2 * static_cast<size_t>(width) * height, "fine flow");
  VkCommandBuffer cmd = submission_.begin();
  vkg::transferToComputeBarrier(cmd);
  stages_.upsample(cmd, in, out, {coarseFlow.width, coarseFlow.height}, {width, height});
  submission_.submitAndWait();
  return download(out, width, height, 2);
}

}  // namespace facsimile::flow::gpu
