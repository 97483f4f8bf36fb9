// GPU backend of Singh's two-stage flow (paper §4.2, eq. 12-21): the stages of
// flow/cpu.cpp in the same order, recorded into one command buffer per compute():
// the pyramids of the frames loaded since the last one, then each requested flow.
#include "flow/gpu.h"

#include <algorithm>
#include <cstring>
#include <string>
#include <utility>

#include "core/error.h"
#include "flow/finite_check.h"
#include "flow/pyramid.h"
#include "flow/request_check.h"
#include "gpu/check.h"
#include "gpu/context.h"

namespace facsimile::flow::gpu {

namespace vkg = ::facsimile::gpu;

namespace {

// Timestamp marks per submission: a flow takes ~3 per level and warp pass.
constexpr uint32_t kMarks = 512;

// A request's readback: flow, covariance and (for parity checks) the full-resolution
// trace, packed one after the other, offsets in planes of one float per pixel.
constexpr VkDeviceSize kC = kCovarianceChannels;
constexpr VkDeviceSize covarianceAt = 2, bandpass1At = covarianceAt + kC, bandpass2At = bandpass1At + 1,
                       uccAt = bandpass2At + 1, sccAt = uccAt + 2;
// Planes a request's readback takes.
constexpr VkDeviceSize readbackPlanes(bool trace) { return trace ? sccAt + kC : covarianceAt + kC; }

Buffer makeStorage(const vkg::Context& context, size_t floats, const char* name) {
  return Buffer(context, floats * sizeof(float), kStageBufferUsage, vkg::MemoryUse::Device, name);
}

void copy(VkCommandBuffer cmd, const Buffer& src, VkDeviceSize srcOffset, const Buffer& dst, VkDeviceSize dstOffset,
          VkDeviceSize bytes) {
  const VkBufferCopy region{srcOffset, dstOffset, bytes};
  vkCmdCopyBuffer(cmd, src.handle(), dst.handle(), 1, &region);
}

}  // namespace

GpuFlow::GpuFlow(const vkg::Context& context, const FlowParams& params)
    : context_(&context),
      params_(params),
      stages_(context.perDevice<GpuStages>()),
      submission_(context),
      slots_(kFlowSlots + 2) {
  validate(params_);
  stages_.prepare(params_);
}

void GpuFlow::setStageTiming(bool on) {
  if (on && !timestamps_ && vkg::Timestamps::supported(*context_))
    timestamps_ = std::make_unique<vkg::Timestamps>(*context_, kMarks);
  stageTiming_ = on && timestamps_;  // a queue without timestamps times nothing
}

GpuFlow::~GpuFlow() {
  try {
    submission_.wait();
  } catch (const std::exception&) {
    // A device lost while waiting: nothing runs on it any more.
  }
}

GpuFlow::Slot& GpuFlow::slotAt(int slot) {
  if (slot < 0 || slot >= kFlowSlots)
    throw Error("flow slot " + std::to_string(slot) + " out of range 0.." + std::to_string(kFlowSlots - 1));
  return slots_[slot];
}

void GpuFlow::load(int slot, const ImageF& gray) { load(slot, gray, wholeFrame(gray.width, gray.height)); }

void GpuFlow::load(int slot, const ImageF& gray, const Roi& roi) {
  loadInto(slotAt(slot), gray, roi);
  kept_.dropSlot(slot);
}

void GpuFlow::loadInto(Slot& s, const ImageF& gray, const Roi& roi) {
  // The device may still read the slot's upload buffer.
  if (submission_.inFlight()) throw Error("GpuFlow::load with a submission in flight: finish() it first");
  checkFramePair(gray, gray, params_);
  checkRoi(roi, gray.width, gray.height, params_);
  const auto sizes = pyramidSizes(gray.width, gray.height, params_.levels);
  s.levels.resize(sizes.size());
  for (size_t l = 0; l < sizes.size(); ++l) {
    Level& level = s.levels[l];
    level.whole = sizes[l];
    level.crop = levelRoi(roi, gray.width, gray.height, static_cast<int>(l));
    // Smaller frames and regions reuse the buffers.
    growLevel(level, static_cast<size_t>(sizes[l].width) * sizes[l].height,
              static_cast<size_t>(level.crop.width) * level.crop.height);
  }
  growUpload(s, gray.bytes());
  s.upload.write(gray.data.data(), gray.bytes());
  s.frameWidth = gray.width;
  s.frameHeight = gray.height;
  s.roi = roi;
  s.loaded = s.pending = true;
}

void GpuFlow::reserve(int width, int height, int regionWidth, int regionHeight) {
  if (submission_.inFlight()) throw Error("GpuFlow::reserve with a submission in flight: finish() it first");
  const bool known = regionWidth > 0 && regionHeight > 0;
  if (width < 1 || height < 1 || regionWidth < 0 || regionHeight < 0 || regionWidth > width || regionHeight > height)
    throw Error("GpuFlow::reserve: a " + std::to_string(regionWidth) + "x" + std::to_string(regionHeight) +
                " region of " + std::to_string(width) + "x" + std::to_string(height) + " frames");
  const size_t frame = static_cast<size_t>(width) * height, region = static_cast<size_t>(regionWidth) * regionHeight;
  const auto sizes = pyramidSizes(width, height, params_.levels);
  for (Slot& s : slots_) {
    if (s.loaded) continue;
    s.levels.resize(sizes.size());
    for (size_t l = 0; l < sizes.size(); ++l) {
      // The band-pass of the whole level: a track loses its face, and its region,
      // now and then.
      const size_t n = static_cast<size_t>(sizes[l].width) * sizes[l].height;
      growLevel(s.levels[l], n, n);
    }
    if (growUpload(s, frame * sizeof(float))) {
      const std::vector<float> zeros(frame, 0.0f);  // its pages mapped now, not by the first load()
      s.upload.write(zeros.data(), frame * sizeof(float));
    }
  }
  ensureScratch(frame);  // a whole level's band-pass runs in it
  if (known) {
    ensureChain(region);
    if (!keptFlow_ || keptFlow_.size() < 2 * region * sizeof(float))
      keptFlow_ = makeStorage(*context_, 2 * region, "kept flow");
    ensureReadback(2 * readbackPlanes(false) * region);
  }

  VkCommandBuffer cmd = submission_.begin();
  auto clear = [&](const Buffer& buffer) {
    if (buffer) vkCmdFillBuffer(cmd, buffer.handle(), 0, VK_WHOLE_SIZE, 0);
  };
  for (const Slot& s : slots_)
    if (!s.loaded)
      for (const Level& level : s.levels) {
        clear(level.gray);
        clear(level.bandpass);
      }
  for (const Buffer* b : {&lowpass_, &warped_, &ucc_, &scc_, &covariance_, &flowA_, &flowB_, &flowC_, &keptFlow_,
                          &nextKept_, &chainStep_, &chainStart_, &readback_})
    clear(*b);
  submission_.submitAndWait();
}

void GpuFlow::growLevel(Level& level, size_t pixels, size_t regionPixels) {
  if (level.grayCapacity < pixels) {
    level.gray = makeStorage(*context_, pixels, "gray");
    level.grayCapacity = pixels;
  }
  if (level.bandpassCapacity < regionPixels) {
    level.bandpass = makeStorage(*context_, regionPixels, "bandpass");
    level.bandpassCapacity = regionPixels;
  }
}

bool GpuFlow::growUpload(Slot& slot, VkDeviceSize bytes) {
  if (slot.upload && slot.upload.size() >= bytes) return false;
  slot.upload = Buffer(*context_, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vkg::MemoryUse::Upload, "flow upload");
  return true;
}

void GpuFlow::ensureScratch(size_t pixels) {
  if (pixels <= scratchPixels_) return;
  lowpass_ = makeStorage(*context_, pixels, "lowpass L1");
  warped_ = makeStorage(*context_, pixels, "warped bandpass2");
  ucc_ = makeStorage(*context_, 2 * pixels, "Ucc");
  scc_ = makeStorage(*context_, kCovarianceChannels * pixels, "Scc");
  covariance_ = makeStorage(*context_, kCovarianceChannels * pixels, "covariance");
  flowA_ = makeStorage(*context_, 2 * pixels, "flow A");
  flowB_ = makeStorage(*context_, 2 * pixels, "flow B");
  flowC_ = makeStorage(*context_, 2 * pixels, "flow C");
  scratchPixels_ = pixels;
}

void GpuFlow::ensureChain(size_t pixels) {
  const VkDeviceSize bytes = 2 * pixels * sizeof(float);
  auto ensure = [&](Buffer& buffer, const char* name) {
    if (!buffer || buffer.size() < bytes) buffer = makeStorage(*context_, 2 * pixels, name);
  };
  ensure(nextKept_, "kept flow");
  ensure(chainStep_, "chain step flow");
  ensure(chainStart_, "chain start flow");
}

void GpuFlow::ensureReadback(size_t floats) {
  if (floats <= readbackFloats_) return;
  readback_ = Buffer(*context_, floats * sizeof(float), VK_BUFFER_USAGE_TRANSFER_DST_BIT, vkg::MemoryUse::Readback,
                     "flow readback");
  readbackFloats_ = floats;
}

void GpuFlow::mark(VkCommandBuffer cmd, Category category) {
  // Past the pool's capacity (many requests in one call) the times are not kept.
  if (!stageTiming_ || marks_.size() >= kMarks) return;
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
  // The two slots past the caller's: a pair never disturbs the frames kept there.
  constexpr int kFirst = kFlowSlots, kSecond = kFlowSlots + 1;
  loadInto(slots_[kFirst], gray1, wholeFrame(gray1.width, gray1.height));
  loadInto(slots_[kSecond], gray2, wholeFrame(gray2.width, gray2.height));
  const FlowRequest request{kFirst, kSecond, &result, trace};
  record(std::span<const FlowRequest>(&request, 1));
  finish();
}

void GpuFlow::recordPyramid(VkCommandBuffer cmd, Slot& s) {
  for (size_t l = 0; l < s.levels.size(); ++l) {
    Level& level = s.levels[l];
    if (l > 0) stages_.downsample(cmd, s.levels[l - 1].gray, level.gray, s.levels[l - 1].whole, level.whole);
    // The band-pass of the level's region alone, each value the whole level's: the
    // crop edge never reaches it (flow/roi.h).
    stages_.bandpass(cmd, level.gray, lowpass_, level.bandpass, level.whole, level.crop, params_);
  }
  s.pending = false;
}

const Buffer& GpuFlow::recordFlow(VkCommandBuffer cmd, const Slot& from, const Slot& to, bool chained) {
  // Coarse to fine, as flow::cpu::flowFromPyramids.
  const Buffer* flow = nullptr;
  for (int l = chained ? 0 : params_.levels - 1; l >= 0; --l) {
    const Level &a = from.levels[l], &b = to.levels[l];
    const LevelSize size = a.size();
    const FlowParams at = levelParams(params_, l, chained);
    for (int pass = 0; pass < params_.warps; ++pass) {
      // Each pass warps frame t+1 by the flow so far, the level's first by the one it
      // starts from, made in the same dispatch: the chain's start, the coarser
      // level's flow upsampled, or none at the coarsest.
      if (pass == 0 && chained) {
        // From the kept flow via → from and this call's via → to (copied there when
        // that request was recorded).
        stages_.betweenWarp(cmd, keptFlow_, chainStep_, chainStart_, b.bandpass, warped_, size);
        flow = &chainStart_;
        mark(cmd, Category::Warp);
      } else if (pass == 0 && l < params_.levels - 1) {
        const Level& coarse = from.levels[l + 1];
        stages_.upsampleWarp(cmd, *flow, flowC_, coarse.size(), size,
                             0.5f * static_cast<float>(a.crop.x) - coarse.crop.x,
                             0.5f * static_cast<float>(a.crop.y) - coarse.crop.y, b.bandpass, warped_);
        flow = &flowC_;
        mark(cmd, Category::Warp);
      } else if (flow) {
        stages_.warp(cmd, b.bandpass, *flow, warped_, size);
        mark(cmd, Category::Warp);
      }
      stages_.correlate(cmd, a.bandpass, flow ? warped_ : b.bandpass, flow, ucc_, scc_, size, at);
      mark(cmd, Category::Correlation);
      flow = &stages_.propagate(cmd, ucc_, scc_, flowA_, flowB_, covariance_, size, at);
      mark(cmd, Category::Propagation);
    }
  }
  return *flow;
}

void GpuFlow::compute(std::span<const FlowRequest> requests) {
  submit(requests);
  finish();
}

void GpuFlow::submit(std::span<const FlowRequest> requests) {
  // The two slots past kFlowSlots are compute(gray1, gray2)'s own.
  for (const FlowRequest& r : requests)
    for (int slot : {r.from, r.to, r.via})
      if (slot >= kFlowSlots)
        throw Error("flow request names slot " + std::to_string(slot) + ", out of range 0.." +
                    std::to_string(kFlowSlots - 1));
  record(requests);
}

void GpuFlow::record(std::span<const FlowRequest> requests) {
  if (submission_.inFlight()) throw Error("GpuFlow::submit with a submission in flight: finish() it first");
  // Check everything before recording anything.
  const std::vector<int> chainedOn = checkChains(requests, kept_);
  size_t pixels = 0, floats = 0, chainPixels = 0;
  for (const FlowRequest& r : requests) {
    const Slot& a = *checkRequest(r, slots_).first;
    const size_t n = static_cast<size_t>(a.roi.width) * a.roi.height;
    // The scratch buffers hold the largest level a flow works on: a small region's
    // crop can be smaller than the whole coarse levels.
    for (const Level& level : a.levels)
      pixels = std::max(pixels, static_cast<size_t>(level.crop.width) * level.crop.height);
    floats += readbackPlanes(r.trace != nullptr) * n;
    if (r.keep || r.via >= 0) chainPixels = std::max(chainPixels, n);
  }
  for (const Slot& s : slots_)
    if (s.pending) pixels = std::max(pixels, static_cast<size_t>(s.frameWidth) * s.frameHeight);
  if (pixels == 0) return;
  ensureScratch(pixels);
  ensureReadback(floats);
  if (chainPixels > 0) ensureChain(chainPixels);
  // Whether a later request of this call starts from request i's flow.
  auto chainedOnBy = [&](size_t i) {
    return std::find(chainedOn.begin(), chainedOn.end(), static_cast<int>(i)) != chainedOn.end();
  };

  VkCommandBuffer cmd = submission_.begin();
  marks_.clear();
  if (stageTiming_) timestamps_->reset(cmd);
  mark(cmd, Category::Transfer);
  std::vector<Slot*> pending;
  for (Slot& s : slots_)
    if (s.pending) pending.push_back(&s);
  if (!pending.empty()) {
    for (const Slot* s : pending)
      copy(cmd, s->upload, 0, s->levels[0].gray, 0,
           static_cast<VkDeviceSize>(s->frameWidth) * s->frameHeight * sizeof(float));
    vkg::transferToComputeBarrier(cmd);
    mark(cmd, Category::Transfer);
    // Pyramid and band-pass of every frame loaded since the last compute, every
    // level, on its region.
    for (Slot* s : pending) recordPyramid(cmd, *s);
    mark(cmd, Category::Bandpass);
  }

  // Each request's flow, then its readback (the layout above). The next request
  // reuses the scratch buffers, so the copies finish first (transfer → compute).
  std::vector<VkDeviceSize> offsets;
  VkDeviceSize offset = 0;
  for (size_t i = 0; i < requests.size(); ++i) {
    const FlowRequest& r = requests[i];
    const Slot &from = slots_[r.from], &to = slots_[r.to];
    const Buffer& flow = recordFlow(cmd, from, to, chainedOn[i] >= 0);
    const VkDeviceSize plane = static_cast<VkDeviceSize>(from.roi.width) * from.roi.height * sizeof(float);
    vkg::computeToTransferBarrier(cmd);
    offsets.push_back(offset);
    copy(cmd, flow, 0, readback_, offset, 2 * plane);
    if (chainedOnBy(i)) copy(cmd, flow, 0, chainStep_, 0, 2 * plane);
    if (r.keep) copy(cmd, flow, 0, nextKept_, 0, 2 * plane);
    if (r.covariance) copy(cmd, covariance_, 0, readback_, offset + covarianceAt * plane, kC * plane);
    if (r.trace) {
      copy(cmd, from.levels[0].bandpass, 0, readback_, offset + bandpass1At * plane, plane);
      copy(cmd, to.levels[0].bandpass, 0, readback_, offset + bandpass2At * plane, plane);
      copy(cmd, ucc_, 0, readback_, offset + uccAt * plane, 2 * plane);
      copy(cmd, scc_, 0, readback_, offset + sccAt * plane, kC * plane);
    }
    offset += readbackPlanes(r.trace != nullptr) * plane;
    if (i + 1 < requests.size()) vkg::transferToComputeBarrier(cmd);
    mark(cmd, Category::Transfer);
  }
  vkg::transferToHostBarrier(cmd);
  submission_.submit();
  submitted_.assign(requests.begin(), requests.end());
  offsets_ = std::move(offsets);
}

void GpuFlow::finish() {
  if (!submission_.inFlight()) return;
  const std::vector<FlowRequest> requests = std::move(submitted_);
  submitted_.clear();
  submission_.wait();
  // Kept by this submission, or none: a kept flow lasts one compute.
  kept_ = {};
  for (const FlowRequest& r : requests)
    if (r.keep) {
      std::swap(keptFlow_, nextKept_);
      kept_ = {r.from, r.to};
    }

  const std::vector<VkDeviceSize>& offsets = offsets_;
  for (size_t i = 0; i < requests.size(); ++i) {
    const FlowRequest& r = requests[i];
    const Slot& s = slots_[r.from];
    const int w = s.roi.width, h = s.roi.height;
    const VkDeviceSize plane = static_cast<VkDeviceSize>(w) * h * sizeof(float);
    const bool whole = s.roi == wholeFrame(s.frameWidth, s.frameHeight);
    // A region's flow lands in cropped_ first, then in the full frame.
    FlowField& target = whole ? *r.out : cropped_;
    auto reuse = [&](ImageF& image, int channels) {
      if (image.width != w || image.height != h || image.channels != channels) image = ImageF(w, h, channels);
    };
    reuse(target.flow, 2);
    readback_.read(target.flow.data.data(), 2 * plane, offsets[i]);
    if (r.covariance) {
      reuse(target.covariance, kCovarianceChannels);
      readback_.read(target.covariance.data.data(), kC * plane, offsets[i] + covarianceAt * plane);
    } else {
      target.covariance = ImageF();
    }
    checkFinite(target, "GPU");
    if (!whole) placeField(cropped_, s.roi, s.frameWidth, s.frameHeight, *r.out);
    if (r.trace) {
      *r.trace = {ImageF(w, h, 1), ImageF(w, h, 1), {ImageF(w, h, 2), ImageF(w, h, kCovarianceChannels)}};
      readback_.read(r.trace->bandpass1.data.data(), plane, offsets[i] + bandpass1At * plane);
      readback_.read(r.trace->bandpass2.data.data(), plane, offsets[i] + bandpass2At * plane);
      readback_.read(r.trace->correlation.ucc.data.data(), 2 * plane, offsets[i] + uccAt * plane);
      readback_.read(r.trace->correlation.scc.data.data(), kC * plane, offsets[i] + sccAt * plane);
    }
  }
  collectTimes();
}

void GpuFlow::cancel() {
  if (!submission_.inFlight()) return;
  submitted_.clear();
  offsets_.clear();
  submission_.wait();
  // A request that kept its flow wrote it to nextKept_: keptFlow_ and kept_ are
  // still those of the submission before (finish() swaps them in).
}

void GpuFlow::collectTimes() {
  times_ = {};
  if (!timestamps_ || marks_.size() < 2 || marks_.size() >= kMarks) return;
  const auto intervals = timestamps_->intervalsMs(static_cast<uint32_t>(marks_.size()));
  for (size_t i = 0; i < intervals.size(); ++i) {
    switch (marks_[i + 1]) {
      case Category::Transfer: times_.transfer += intervals[i]; break;
      case Category::Bandpass: times_.bandpass += intervals[i]; break;
      case Category::Warp: times_.warp += intervals[i]; break;
      case Category::Correlation: times_.correlation += intervals[i]; break;
      case Category::Propagation: times_.propagation += intervals[i]; break;
    }
  }
  times_.valid = true;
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
  return bandpass(gray, wholeFrame(gray.width, gray.height), params);
}

ImageF StageRunner::bandpass(const ImageF& gray, const Roi& region, const FlowParams& params) {
  if (region.x < 0 || region.y < 0 || region.width < 1 || region.height < 1 || region.x + region.width > gray.width ||
      region.y + region.height > gray.height)
    throw Error("StageRunner::bandpass: a region outside the " + std::to_string(gray.width) + "x" +
                std::to_string(gray.height) + " image");
  const Buffer in = upload(gray, "gray");
  const Buffer lowpass = storage(gray.pixels(), "lowpass");
  const Buffer out = storage(static_cast<size_t>(region.width) * region.height, "bandpass");
  VkCommandBuffer cmd = submission_.begin();
  vkg::transferToComputeBarrier(cmd);
  stages_.bandpass(cmd, in, lowpass, out, {gray.width, gray.height}, region, params);
  submission_.submitAndWait();
  return download(out, region.width, region.height, 1);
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
  const Buffer* current = &stages_.propagate(cmd, ucc, scc, a, b, cov, {w, h}, params);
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

ImageF StageRunner::between(const ImageF& toFrom, const ImageF& toTo) {
  const Buffer a = upload(toFrom, "flow A to F"), b = upload(toTo, "flow A to T");
  const Buffer out = storage(2 * toFrom.pixels(), "flow F to T");
  VkCommandBuffer cmd = submission_.begin();
  vkg::transferToComputeBarrier(cmd);
  stages_.between(cmd, a, b, out, {toFrom.width, toFrom.height});
  submission_.submitAndWait();
  return download(out, toFrom.width, toFrom.height, 2);
}

std::pair<ImageF, ImageF> StageRunner::upsampleWarp(const ImageF& coarseFlow, const ImageF& src, float offsetX,
                                                    float offsetY) {
  const int w = src.width, h = src.height;
  const Buffer coarse = upload(coarseFlow, "coarse flow"), image = upload(src, "src");
  const Buffer fine = storage(2 * src.pixels(), "fine flow"), warped = storage(src.pixels(), "warped");
  VkCommandBuffer cmd = submission_.begin();
  vkg::transferToComputeBarrier(cmd);
  stages_.upsampleWarp(cmd, coarse, fine, {coarseFlow.width, coarseFlow.height}, {w, h}, offsetX, offsetY, image,
                       warped);
  submission_.submitAndWait();
  return {download(fine, w, h, 2), download(warped, w, h, 1)};
}

std::pair<ImageF, ImageF> StageRunner::betweenWarp(const ImageF& toFrom, const ImageF& toTo, const ImageF& src) {
  const int w = src.width, h = src.height;
  const Buffer a = upload(toFrom, "flow A to F"), b = upload(toTo, "flow A to T"), image = upload(src, "src");
  const Buffer start = storage(2 * src.pixels(), "flow F to T"), warped = storage(src.pixels(), "warped");
  VkCommandBuffer cmd = submission_.begin();
  vkg::transferToComputeBarrier(cmd);
  stages_.betweenWarp(cmd, a, b, start, image, warped, {w, h});
  submission_.submitAndWait();
  return {download(start, w, h, 2), download(warped, w, h, 1)};
}

}  // namespace facsimile::flow::gpu
