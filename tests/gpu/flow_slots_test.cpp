// The slot API (GpuFlow / CpuFlow load + compute(requests), app's TrackFlows): frames
// loaded once give, flow for flow, the pair API's answer bit for bit; the CPU twin
// agrees with the GPU; a region of interest (flow/roi.h) gives the whole frame's
// flow inside its box (measured, printed, bounded) and NaN outside; a chained step
// flow is nearer the exact flow than the pair's; and misuse is refused.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "flow/flow_runner.h"
#include "track/track_flows.h"
#include "core/error.h"
#include "flow/cpu.h"
#include "flow/cpu_flow.h"
#include "flow/gpu.h"
#include "flow/metrics.h"
#include "flow/roi.h"
#include "flow/synthetic.h"
#include "support/gpu_test.h"
#include "support/region_sequence.h"
#include "support/test_images.h"

namespace facsimile::flow {
namespace {

using testing::gpuContext;

bool exactDevice() { return gpuContext().info().isLavapipe(); }

// Motion a region has to follow beyond kRoiMargin (motion::RegionTracker::kReanchorDistance).
constexpr int kMotionAllowance = 12;

double maxDifference(const ImageF& a, const ImageF& b) { return compareImages(a, b).maxAbs; }

// The same floats, bit for bit, NaN outside a region included.
bool sameBits(const ImageF& a, const ImageF& b) {
  return a.width == b.width && a.height == b.height && a.channels == b.channels &&
         std::memcmp(a.data.data(), b.data.data(), a.data.size() * sizeof(float)) == 0;
}

// |a - b| (endpoint distance) over the pixels of `box`, and whether every pixel
// outside `roi` is NaN in `a`.
struct BoxDifference {
  double mean = 0, max = 0;
  double above = 0;  // share of the box's pixels more than 0.05 px apart
  bool nanOutside = true;
};
BoxDifference inBox(const ImageF& a, const ImageF& b, const Box& box, const Roi& roi) {
  BoxDifference d;
  long n = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      if (!roi.contains(x, y)) {
        d.nanOutside = d.nanOutside && std::isnan(a.at(x, y, 0)) && std::isnan(a.at(x, y, 1));
        continue;
      }
      if (x < box.minX || x > box.maxX || y < box.minY || y > box.maxY) continue;
      const double e = std::hypot(a.at(x, y, 0) - b.at(x, y, 0), a.at(x, y, 1) - b.at(x, y, 1));
      d.mean += e;
      d.max = std::max(d.max, std::isnan(e) ? 1e30 : e);
      d.above += !(e <= 0.05);
      ++n;
    }
  d.mean /= std::max(n, 1L);
  d.above /= std::max(n, 1L);
  return d;
}

// Megamind's face, 440×330, and three later frames: real motion of a talking head.
struct Frames {
  std::vector<ImageF> images;
};
const Frames& megamind() {
  static const Frames frames{{testing::megamindFace(30), testing::megamindFace(31), testing::megamindFace(32),
                              testing::megamindFace(36)}};
  return frames;
}

class FlowSlotsTest : public testing::GpuTest {};

// Two flows to one target in one submission, then (the next frame) two more from a
// pyramid kept since: each equals compute(a, b) bit for bit.
TEST_F(FlowSlotsTest, SlotsGiveThePairFlowBitForBit) {
  const auto& f = megamind().images;
  const FlowParams params = preset("facsimile");
  gpu::GpuFlow pairs(gpuContext(), params), slots(gpuContext(), params);
  slots.load(0, f[0]);
  slots.load(1, f[1]);
  slots.load(2, f[2]);
  FlowField step, anchored;
  const FlowRequest first[] = {{1, 2, &step}, {0, 2, &anchored}};
  slots.compute(first);
  const FlowField stepPair = pairs.compute(f[1], f[2]), anchoredPair = pairs.compute(f[0], f[2]);
  EXPECT_GT(flowStats(anchoredPair.flow).meanMagnitude, 0.1);
  EXPECT_EQ(maxDifference(step.flow, stepPair.flow), 0.0);
  EXPECT_EQ(maxDifference(step.covariance, stepPair.covariance), 0.0);
  EXPECT_EQ(maxDifference(anchored.flow, anchoredPair.flow), 0.0);
  EXPECT_EQ(maxDifference(anchored.covariance, anchoredPair.covariance), 0.0);

  // Slots 0 and 2 are not loaded again: their pyramids from the first call serve.
  slots.load(3, f[3]);
  const FlowRequest second[] = {{2, 3, &step}, {0, 3, &anchored}};
  slots.compute(second);
  EXPECT_EQ(maxDifference(step.flow, pairs.compute(f[2], f[3]).flow), 0.0);
  EXPECT_EQ(maxDifference(anchored.flow, pairs.compute(f[0], f[3]).flow), 0.0);
}

// The region's flow against the whole frame's, inside the box, on real motion
// (frame 30 to 31 and to 36) and on a known affine motion (also against the truth).
TEST_F(FlowSlotsTest, RegionGivesTheWholeFramesFlowInsideItsBox) {
  const auto& f = megamind().images;
  const FlowParams params = preset("facsimile");
  gpu::GpuFlow flow(gpuContext(), params);
  const Box box{140, 70, 300, 260};  // Megamind's head in the 440×330 window
  // The margin for the crop edge plus the motion the box may see (up to ~12 px here,
  // the tracker's re-anchoring distance): flow/roi.h's rule.
  const Roi roi = roiAround(box, kRoiMargin + kMotionAllowance, 440, 330, params);
  std::printf("[roi] region %dx%d at (%d, %d): %.2fx fewer pixels\n", roi.width, roi.height, roi.x, roi.y,
              440.0 * 330 / (roi.width * roi.height));
  const WarpedPair affine = warpPair(f[0], Motion::affine(1.02, 0.01, -0.015, 0.99, 2.5, -1.5, 220, 165));
  struct Case {
    const char* name;
    const ImageF &a, &b;
  } cases[] = {{"megamind 30 -> 31", f[0], f[1]}, {"megamind 30 -> 36", f[0], f[3]},
               {"affine", affine.frame1, affine.frame2}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    flow.load(0, c.a, roi);
    flow.load(1, c.b, roi);
    FlowField cropped;
    const FlowRequest request{0, 1, &cropped};
    flow.compute(std::span(&request, 1));
    const FlowField whole = flow.compute(c.a, c.b);
    ASSERT_TRUE(cropped.flow.sameShape(whole.flow));
    const BoxDifference d = inBox(cropped.flow, whole.flow, box, roi);
    std::printf("[roi] %-18s inside the box: mean %.2g px, max %.2g px, %.3f%% of pixels > 0.05 px (mean |U| %.2f px)\n",
                c.name, d.mean, d.max, 100.0 * d.above, flowStats(whole.flow).meanMagnitude);
    EXPECT_TRUE(d.nanOutside);
    // Measured on lavapipe: mean ≤ 4e-4 px; max 2.5e-4 px, but for 30 -> 36, where
    // the head moves ~10 px, 0.12% of the box's pixels differ by more than 0.05 px
    // (at most 0.46 px).
    EXPECT_LE(d.mean, 1e-3);
    EXPECT_LE(d.above, 5e-3);
  }
}

// A region smaller than the whole coarse levels it is computed with (a 40×40 crop;
// level 2 of 440×330 is 110×83): finite inside, NaN outside, and the same on a
// fresh GpuFlow as on one whose buffers were made for whole frames before.
TEST_F(FlowSlotsTest, SmallRegionSmallerThanTheCoarseLevels) {
  const auto& f = megamind().images;
  const FlowParams params = preset("facsimile");
  const Roi roi = roiAround({200, 150, 230, 180}, 5, 440, 330, params);
  ASSERT_LT(roi.width * roi.height, 110 * 83);
  gpu::GpuFlow fresh(gpuContext(), params), used(gpuContext(), params);
  used.compute(f[0], f[1]);
  FlowField a, b;
  for (const auto& [flow, out] : {std::pair{&fresh, &a}, std::pair{&used, &b}}) {
    flow->load(0, f[0], roi);
    flow->load(1, f[1], roi);
    const FlowRequest request{0, 1, out};
    flow->compute(std::span(&request, 1));
  }
  const Box inside{static_cast<double>(roi.x), static_cast<double>(roi.y), roi.x + roi.width - 1.0,
                   roi.y + roi.height - 1.0};
  const BoxDifference d = inBox(a.flow, b.flow, inside, roi);
  EXPECT_TRUE(d.nanOutside);
  EXPECT_EQ(d.max, 0.0);  // also: no NaN inside
}

// CpuFlow is GpuFlow's twin: the same loads and requests, the same answers (bit for
// bit on lavapipe), with and without a region, with and without the covariance; and
// a whole-frame request equals cpu::computeFlow exactly.
TEST_F(FlowSlotsTest, CpuSlotsAreTheGpuSlotsTwin) {
  // A 200×160 part of the face keeps the CPU reference quick.
  const ImageF a = testing::crop(megamind().images[0], 120, 80, 200, 160);
  const ImageF b = testing::crop(megamind().images[3], 120, 80, 200, 160);
  const FlowParams params = preset("facsimile");
  cpu::CpuFlow cpuFlow(params);
  gpu::GpuFlow gpuFlow(gpuContext(), params);
  const Roi roi = roiAround({60, 40, 130, 120}, 16, 200, 160, params);
  for (const Roi& r : {wholeFrame(200, 160), roi}) {
    cpuFlow.load(0, a, r);
    cpuFlow.load(1, b, r);
    gpuFlow.load(0, a, r);
    gpuFlow.load(1, b, r);
    FlowField fromCpu, fromGpu;
    FlowTrace cpuTrace, gpuTrace;
    const FlowRequest cpuRequest{0, 1, &fromCpu, &cpuTrace}, gpuRequest{0, 1, &fromGpu, &gpuTrace};
    cpuFlow.compute(std::span(&cpuRequest, 1));
    gpuFlow.compute(std::span(&gpuRequest, 1));
    const double tolerance = exactDevice() ? 0.0 : 1e-3;
    // NaN outside on both sides compares as a difference: compare inside only.
    const BoxDifference d = inBox(fromGpu.flow, fromCpu.flow, {0, 0, 200, 160}, r);
    EXPECT_LE(d.max, tolerance);
    EXPECT_TRUE(d.nanOutside);
    EXPECT_LE(maxDifference(gpuTrace.bandpass1, cpuTrace.bandpass1), 0.0);
    EXPECT_LE(maxDifference(gpuTrace.correlation.ucc, cpuTrace.correlation.ucc), exactDevice() ? 0.0 : 1e-3);
    EXPECT_EQ(gpuTrace.bandpass1.width, r.width);
    if (r == wholeFrame(200, 160)) {
      EXPECT_EQ(maxDifference(fromCpu.flow, cpu::computeFlow(a, b, params).flow), 0.0);
    }
    // Without its covariance, the same flow and an empty covariance, on both.
    FlowField bareCpu, bareGpu;
    const FlowRequest bareCpuRequest{0, 1, &bareCpu, nullptr, -1, false, false},
        bareGpuRequest{0, 1, &bareGpu, nullptr, -1, false, false};
    cpuFlow.compute(std::span(&bareCpuRequest, 1));
    gpuFlow.compute(std::span(&bareGpuRequest, 1));
    EXPECT_TRUE(bareCpu.covariance.empty());
    EXPECT_TRUE(bareGpu.covariance.empty());
    EXPECT_FALSE(fromGpu.covariance.empty());
    EXPECT_EQ(inBox(bareCpu.flow, fromCpu.flow, {0, 0, 200, 160}, r).max, 0.0);
    EXPECT_EQ(inBox(bareGpu.flow, fromGpu.flow, {0, 0, 200, 160}, r).max, 0.0);
  }
}

// TrackFlows, the loop's pattern (anchor, next, re-anchor), gives what the pairs give.
TEST_F(FlowSlotsTest, TrackFlowsFollowsTheAnchoredLoop) {
  const auto& f = megamind().images;
  const FlowParams params = preset("facsimile");
  flow::FlowRunner runner(flow::Backend::Gpu, params);
  gpu::GpuFlow pairs(gpuContext(), params);
  track::TrackFlows flows(runner, /*chained=*/false);
  const Roi whole = wholeFrame(440, 330);
  flows.start(f[0], whole);
  FlowField step, fromAnchor;
  flows.next(f[1], step, fromAnchor);  // anchor = previous: one flow
  EXPECT_EQ(maxDifference(step.flow, pairs.compute(f[0], f[1]).flow), 0.0);
  EXPECT_EQ(maxDifference(fromAnchor.flow, step.flow), 0.0);
  flows.next(f[2], step, fromAnchor);
  EXPECT_EQ(maxDifference(step.flow, pairs.compute(f[1], f[2]).flow), 0.0);
  EXPECT_EQ(maxDifference(fromAnchor.flow, pairs.compute(f[0], f[2]).flow), 0.0);
  flows.reanchor(whole);  // same region: the slot is kept, nothing reloaded
  flows.next(f[3], step, fromAnchor);
  const FlowField expected = pairs.compute(f[2], f[3]);
  EXPECT_EQ(maxDifference(step.flow, expected.flow), 0.0);
  EXPECT_EQ(maxDifference(fromAnchor.flow, expected.flow), 0.0);
  // A region reloads the kept frames cropped to it: the flows are the region's, as
  // a GpuFlow loaded with it by hand gives them.
  const Roi roi = roiAround({140, 70, 300, 260}, kRoiMargin + kMotionAllowance, 440, 330, params);
  flows.next(f[1], step, fromAnchor);  // anchor f[2], previous f[1]
  flows.setRoi(roi);
  flows.next(f[0], step, fromAnchor);
  EXPECT_EQ(flows.roi(), roi);
  gpu::GpuFlow byHand(gpuContext(), params);
  byHand.load(0, f[2], roi);
  byHand.load(1, f[1], roi);
  byHand.load(2, f[0], roi);
  FlowField stepByHand, fromAnchorByHand;
  const FlowRequest requests[] = {{1, 2, &stepByHand}, {0, 2, &fromAnchorByHand}};
  byHand.compute(requests);
  EXPECT_TRUE(std::isnan(step.flow.at(0, 0, 0)));
  const Box inside{static_cast<double>(roi.x), static_cast<double>(roi.y), roi.x + roi.width - 1.0,
                   roi.y + roi.height - 1.0};
  EXPECT_EQ(inBox(step.flow, stepByHand.flow, inside, roi).max, 0.0);
  EXPECT_EQ(inBox(fromAnchor.flow, fromAnchorByHand.flow, inside, roi).max, 0.0);
  // Re-anchoring with a new region reloads the previous frame, now the anchor.
  flows.reanchor(wholeFrame(440, 330));
  flows.next(f[3], step, fromAnchor);
  EXPECT_EQ(maxDifference(step.flow, pairs.compute(f[0], f[3]).flow), 0.0);
  EXPECT_EQ(maxDifference(fromAnchor.flow, step.flow), 0.0);
}

// Chained (TrackFlows' default): the anchor flow is the pairs' to the bit; the step
// flow, refined at full resolution from the flow between the anchor flows, explains
// the two frames about as well as the pairs' (grey-level residual on the face); redone
// through the pyramid, and after re-anchoring, the flows are the pairs' again.
TEST_F(FlowSlotsTest, ChainedTrackFlowsRefineTheStepFromTheAnchorFlows) {
  const auto& f = megamind().images;
  const FlowParams params = preset("facsimile");
  flow::FlowRunner runner(flow::Backend::Gpu, params);
  gpu::GpuFlow pairs(gpuContext(), params);
  track::TrackFlows flows(runner);
  const Roi whole = wholeFrame(440, 330);
  const Box face{160, 90, 290, 250};
  flows.start(f[0], whole);
  FlowField step, fromAnchor;
  flows.next(f[1], step, fromAnchor);  // anchor = previous: one flow, kept
  EXPECT_EQ(maxDifference(step.flow, pairs.compute(f[0], f[1]).flow), 0.0);
  for (int i : {2, 3}) {
    flows.next(f[i], step, fromAnchor);
    EXPECT_EQ(maxDifference(fromAnchor.flow, pairs.compute(f[0], f[i]).flow), 0.0);
    const FlowField direct = pairs.compute(f[i - 1], f[i]);
    const BoxDifference d = inBox(step.flow, direct.flow, face, whole);
    // Which explains the frames better: mean |I(t-1)(x) - I(t)(x + U(x))| on the face.
    auto residual = [&](const ImageF& flow) {
      const ImageF warped = cpu::warp(f[i], flow);
      double sum = 0;
      long n = 0;
      for (int y = static_cast<int>(face.minY); y <= face.maxY; ++y)
        for (int x = static_cast<int>(face.minX); x <= face.maxX; ++x, ++n)
          sum += std::fabs(warped.at(x, y) - f[i - 1].at(x, y));
      return sum / static_cast<double>(n);
    };
    const double chainedResidual = residual(step.flow), directResidual = residual(direct.flow);
    std::printf("[chain] step flow to frame %d, chained against through the pyramid, on the face: mean %.4f px, "
                "max %.3f px, %.2f%% over 0.05 px; grey residual %.3f against %.3f\n",
                i, d.mean, d.max, 100 * d.above, chainedResidual, directResidual);
    // Measured 1.597 against 1.530 grey levels (adjacent frames) and 3.172 against
    // 2.893 (four frames apart): the flows differ where the face's texture is weak.
    // With the finest level's search and K for the chain instead of the preset's
    // chained_search and chained_iterations, 1.585 and 3.147: a flow closer to the
    // grey levels, but further from the truth (flow/params.cpp).
    EXPECT_LE(chainedResidual, 1.15 * directResidual);
    EXPECT_TRUE(flows.lastStepChained());
  }
  // The step again through the pyramid (a chained step that lost the face): the
  // pairs' flow; the kept flow goes with it, so the next step takes the pyramid too.
  FlowField redone;
  flows.redoStep(redone);
  EXPECT_EQ(maxDifference(redone.flow, pairs.compute(f[2], f[3]).flow), 0.0);
  flows.next(f[1], step, fromAnchor);
  EXPECT_FALSE(flows.lastStepChained());
  EXPECT_EQ(maxDifference(step.flow, pairs.compute(f[3], f[1]).flow), 0.0);
  EXPECT_EQ(maxDifference(fromAnchor.flow, pairs.compute(f[0], f[1]).flow), 0.0);
  flows.reanchor(whole);
  flows.next(f[0], step, fromAnchor);
  EXPECT_FALSE(flows.lastStepChained());
  EXPECT_EQ(maxDifference(step.flow, pairs.compute(f[1], f[0]).flow), 0.0);
  EXPECT_EQ(maxDifference(fromAnchor.flow, step.flow), 0.0);
}

// Against the exact flows of a synthetic sequence (support/region_sequence.h's 60-step
// script on a Megamind face: the head turns, nods and drifts while the brows, eyes and
// mouth move), the mean end-point error of every step flow on the face: chained, with
// the preset's own search and K for a chain (chained_search, chained_iterations), the
// step is nearer the truth than with the finest level's, and both are nearer than the
// pair's flow through the whole pyramid.
TEST_F(FlowSlotsTest, ChainedStepFlowIsNearestTheTruth) {
  const testing::RegionSequence seq = testing::makeRegionSequence(
      testing::megamindFace(30), testing::megamindRegions(), testing::expressionScript(60), /*falloff=*/8.0);
  const int w = seq.frames[0].width, h = seq.frames[0].height;
  // The face quad's bounds in the first frame, less 4 px.
  Box face{static_cast<double>(w), static_cast<double>(h), 0.0, 0.0};
  for (const motion::Point& p : seq.truth[0][motion::RegionId::Face])
    face = {std::min(face.minX, p.x), std::min(face.minY, p.y), std::max(face.maxX, p.x), std::max(face.maxY, p.y)};
  face = {face.minX + 4, face.minY + 4, face.maxX - 4, face.maxY - 4};
  auto stepError = [&](const FlowParams& params, bool chained) {
    flow::FlowRunner runner(flow::Backend::Gpu, params, &gpuContext());
    track::TrackFlows flows(runner, chained);
    flows.start(seq.frames[0], wholeFrame(w, h));
    FlowField step, fromAnchor;
    double sum = 0.0;  // the box is the same every frame: the mean of the frames' means
    for (size_t t = 0; t + 1 < seq.frames.size(); ++t) {
      flows.next(seq.frames[t + 1], step, fromAnchor);
      sum += inBox(step.flow, seq.flows[t], face, wholeFrame(w, h)).mean;
    }
    return sum / static_cast<double>(seq.frames.size() - 1);
  };
  const FlowParams params = preset("facsimile");
  FlowParams finest = params;
  finest.chainedSearch = finest.chainedIterations = -1;
  const double pairs = stepError(params, false), chainedFinest = stepError(finest, true),
               chained = stepError(params, true);
  std::printf("[chain] step flows against the exact ones, mean EPE on the face: each pair through the pyramid %.4f "
              "px; chained with the finest level's search and K %.4f, with the preset's for a chain %.4f\n",
              pairs, chainedFinest, chained);
  // Measured 0.1750, 0.0886 and 0.0692 px.
  EXPECT_LT(chained, 0.9 * chainedFinest);
  EXPECT_LT(chainedFinest, 0.75 * pairs);
}

// A chained request on the CPU twin is the GPU's, bit for bit on lavapipe; chains
// without their kept flow are refused on both.
TEST_F(FlowSlotsTest, ChainedRequestsMatchTheirCpuTwinAndNeedTheirKeptFlow) {
  const FlowParams params = preset("facsimile");
  cpu::CpuFlow cpuFlow(params);
  gpu::GpuFlow gpuFlow(gpuContext(), params);
  std::vector<ImageF> f;
  for (int i : {0, 1, 3}) f.push_back(testing::crop(megamind().images[i], 120, 80, 200, 160));
  FlowField cpuStep, cpuAnchor, gpuStep, gpuAnchor;
  auto both = [&](auto&& action) {
    action(cpuFlow, cpuStep, cpuAnchor);
    action(gpuFlow, gpuStep, gpuAnchor);
  };
  both([&](auto& flow, FlowField& step, FlowField& anchor) {
    flow.load(0, f[0]);
    flow.load(1, f[1]);
    const FlowRequest keep{0, 1, &step, nullptr, -1, true};
    flow.compute(std::span(&keep, 1));
    flow.load(2, f[2]);
    const FlowRequest chained[] = {{0, 2, &anchor, nullptr, -1, true}, {1, 2, &step, nullptr, 0, false}};
    flow.compute(chained);
  });
  EXPECT_LE(maxDifference(gpuStep.flow, cpuStep.flow), exactDevice() ? 0.0 : 1e-3);
  EXPECT_LE(maxDifference(gpuStep.covariance, cpuStep.covariance), exactDevice() ? 0.0 : 1e-3);
  both([&](auto& flow, FlowField& step, FlowField& anchor) {
    // The last compute kept 0 → 2: a chain via 1 has nothing kept.
    const FlowRequest wrong[] = {{1, 0, &anchor}, {2, 0, &step, nullptr, 1, false}};
    EXPECT_THROW(flow.compute(wrong), Error);
    // Loading slot 2 again drops the kept flow 0 → 2.
    flow.load(2, f[2]);
    const FlowRequest dropped[] = {{0, 1, &anchor, nullptr, -1, true}, {2, 1, &step, nullptr, 0, false}};
    EXPECT_THROW(flow.compute(dropped), Error);
    // No earlier request from the via slot, and two keeps, are refused too.
    const FlowRequest keep{0, 2, &anchor, nullptr, -1, true};
    flow.compute(std::span(&keep, 1));
    const FlowRequest noEarlier{2, 1, &step, nullptr, 0, false};
    EXPECT_THROW(flow.compute(std::span(&noEarlier, 1)), Error);
    const FlowRequest twoKeeps[] = {{0, 1, &anchor, nullptr, -1, true}, {1, 2, &step, nullptr, -1, true}};
    EXPECT_THROW(flow.compute(twoKeeps), Error);
  });
}

// A cancelled submission (a flow computed ahead, then not wanted) fills nothing and
// leaves the flow kept before it kept, on both backends: the same requests computed
// next give what they give where nothing was cancelled, to the bit.
TEST_F(FlowSlotsTest, CancelledRequestsFillNothingAndKeepTheKeptFlow) {
  const FlowParams params = preset("facsimile");
  std::vector<ImageF> f;
  for (int i : {0, 1, 3}) f.push_back(testing::crop(megamind().images[i], 120, 80, 200, 160));
  auto check = [&](auto& flow, auto& reference, const char* backend) {
    SCOPED_TRACE(backend);
    FlowField step[2], anchor[2], kept;
    for (auto* each : {&flow, &reference}) {
      each->load(0, f[0]);
      each->load(1, f[1]);
      const FlowRequest keep{0, 1, &kept, nullptr, -1, true};
      each->compute(std::span(&keep, 1));
    }
    flow.load(2, f[0]);  // the wrong frame, computed ahead and withdrawn
    const FlowRequest early[] = {{0, 2, &anchor[0], nullptr, -1, true}, {1, 2, &step[0], nullptr, 0, false}};
    flow.submit(early);
    flow.cancel();
    EXPECT_TRUE(step[0].flow.empty());
    EXPECT_TRUE(anchor[0].flow.empty());
    flow.cancel();  // nothing submitted: nothing to do
    for (auto* each : {&flow, &reference}) {
      const int i = each == &flow ? 0 : 1;
      each->load(2, f[2]);
      const FlowRequest chained[] = {{0, 2, &anchor[i], nullptr, -1, true}, {1, 2, &step[i], nullptr, 0, false}};
      each->compute(chained);  // chains on 0 → 1, kept before the cancel
    }
    EXPECT_EQ(maxDifference(step[0].flow, step[1].flow), 0.0);
    EXPECT_EQ(maxDifference(anchor[0].flow, anchor[1].flow), 0.0);
  };
  {
    cpu::CpuFlow flow(params), reference(params);
    check(flow, reference, "cpu");
  }
  gpu::GpuFlow flow(gpuContext(), params), reference(gpuContext(), params);
  check(flow, reference, "gpu");
}

// TrackFlows::withdrawNext: the next frame's flows submitted and taken back leave the
// track as it was — the same frame's flows, chained on the kept anchor flow, a
// redone step and the frame after are those of a track that never looked ahead, to
// the bit — and what cannot run with flows submitted is refused.
TEST_F(FlowSlotsTest, WithdrawnNextLeavesTrackFlowsAsBefore) {
  const auto& f = megamind().images;
  const FlowParams params = preset("facsimile");
  flow::FlowRunner plainRunner(flow::Backend::Gpu, params), aheadRunner(flow::Backend::Gpu, params);
  track::TrackFlows plain(plainRunner), ahead(aheadRunner);
  const Roi roi = roiAround({160, 90, 290, 250}, kRoiMargin + kMotionAllowance, 440, 330, params);
  FlowField step[2], fromAnchor[2], spare, spareAnchor;
  auto both = [&](auto&& action) {
    action(plain, step[0], fromAnchor[0]);
    action(ahead, step[1], fromAnchor[1]);
  };
  auto expectSame = [&] {
    EXPECT_TRUE(sameBits(step[0].flow, step[1].flow));
    EXPECT_TRUE(sameBits(fromAnchor[0].flow, fromAnchor[1].flow));
    EXPECT_EQ(plain.lastStepChained(), ahead.lastStepChained());
  };
  both([&](track::TrackFlows& flows, FlowField& s, FlowField& a) {
    flows.start(f[0], roi);
    flows.next(f[1], s, a);
    flows.next(f[2], s, a);
  });
  // A frame looked ahead to and withdrawn (begin() was given another), then the
  // right one: chained on the anchor flow kept before.
  ahead.submitNext(f[1], spare, spareAnchor);
  EXPECT_TRUE(ahead.submitted());
  EXPECT_THROW(ahead.setRoi(roi), Error);
  EXPECT_THROW(ahead.reanchor(roi), Error);
  EXPECT_THROW(ahead.start(f[0], roi), Error);
  EXPECT_THROW(ahead.redoStep(spare), Error);
  ahead.withdrawNext();
  EXPECT_FALSE(ahead.submitted());
  EXPECT_THROW(ahead.withdrawNext(), Error);
  EXPECT_TRUE(spare.flow.empty());
  both([&](track::TrackFlows& flows, FlowField& s, FlowField& a) { flows.next(f[3], s, a); });
  EXPECT_TRUE(ahead.lastStepChained());
  expectSame();
  // Looked ahead, then the step redone (the chained step lost the face): the
  // pyramid's step, and the frame after not chained.
  ahead.submitNext(f[1], spare, spareAnchor);
  ahead.withdrawNext();
  EXPECT_TRUE(ahead.lastStepChained());  // f[3]'s, as before submitNext
  both([&](track::TrackFlows& flows, FlowField& s, FlowField&) { flows.redoStep(s); });
  expectSame();
  both([&](track::TrackFlows& flows, FlowField& s, FlowField& a) { flows.next(f[1], s, a); });
  EXPECT_FALSE(ahead.lastStepChained());
  expectSame();
  // While a chained next() is submitted, lastStepChained() still tells of the last
  // finished one, which was not: the fits of that frame ask it.
  ahead.submitNext(f[2], spare, spareAnchor);
  EXPECT_FALSE(ahead.lastStepChained());
  ahead.finishNext();
  EXPECT_TRUE(ahead.lastStepChained());
}

// GpuFlow::reserve makes the buffers ahead of the frames: the flows are the same to
// the bit, a slot loaded before keeps its frame, and sizes that cannot be are refused.
TEST_F(FlowSlotsTest, ReservedBuffersGiveTheSameFlows) {
  const auto& f = megamind().images;
  const FlowParams params = preset("facsimile");
  gpu::GpuFlow reserved(gpuContext(), params), plain(gpuContext(), params);
  const Roi roi = roiAround({160, 90, 290, 250}, kRoiMargin + kMotionAllowance, 440, 330, params);
  reserved.load(0, f[0], roi);  // before reserve(): kept as it is
  reserved.reserve(440, 330, roi.width, roi.height);
  EXPECT_THROW(reserved.reserve(440, 330, 441, 100), Error);
  EXPECT_THROW(reserved.reserve(0, 330, 0, 0), Error);
  plain.load(0, f[0], roi);
  FlowField step[2], anchor[2];
  for (auto* flow : {&reserved, &plain}) {
    const int i = flow == &reserved ? 0 : 1;
    flow->load(1, f[1], roi);
    flow->load(2, f[2], roi);
    const FlowRequest keep{0, 1, &step[i], nullptr, -1, true};
    flow->compute(std::span(&keep, 1));
    const FlowRequest chained[] = {{0, 2, &anchor[i], nullptr, -1, true}, {1, 2, &step[i], nullptr, 0, false}};
    flow->compute(chained);
  }
  EXPECT_TRUE(sameBits(anchor[0].flow, anchor[1].flow));
  EXPECT_TRUE(sameBits(step[0].flow, step[1].flow));
  EXPECT_TRUE(sameBits(step[0].covariance, step[1].covariance));
}

TEST_F(FlowSlotsTest, RefusesMisuse) {
  const auto& f = megamind().images;
  const FlowParams params = preset("facsimile");
  gpu::GpuFlow flow(gpuContext(), params);
  cpu::CpuFlow cpuFlow(params);
  FlowField out;
  EXPECT_THROW(flow.load(-1, f[0]), Error);
  EXPECT_THROW(flow.load(kFlowSlots, f[0]), Error);
  EXPECT_THROW(cpuFlow.load(kFlowSlots, f[0]), Error);
  const FlowRequest empty{0, 1, &out};
  EXPECT_THROW(flow.compute(std::span(&empty, 1)), Error);  // nothing loaded
  EXPECT_THROW(cpuFlow.compute(std::span(&empty, 1)), Error);
  flow.load(0, f[0]);
  flow.load(1, f[1], roiAround({140, 70, 300, 260}, 24, 440, 330, params));
  EXPECT_THROW(flow.compute(std::span(&empty, 1)), Error);  // regions differ
  const FlowRequest noOutput{0, 0, nullptr};
  EXPECT_THROW(flow.compute(std::span(&noOutput, 1)), Error);
  EXPECT_THROW(flow.load(0, f[0], Roi{1, 0, 100, 100}), InputError);  // odd origin
  EXPECT_THROW(flow.load(0, f[0], Roi{0, 0, 500, 100}), InputError);  // outside
  EXPECT_THROW(flow.load(0, ImageF(40, 40)), InputError);             // too small for 4 levels
  EXPECT_THROW(cpuFlow.load(2, f[0], Roi{0, 0, 10, 10}), InputError);  // too small a region
  // A refused load leaves the slot as it was: slot 0 still holds f[0], whole.
  const FlowRequest self{0, 0, &out};
  EXPECT_NO_THROW(flow.compute(std::span(&self, 1)));
  EXPECT_EQ(maxDifference(out.flow, flow.compute(f[0], f[0]).flow), 0.0);
  // The pair computation's own two slots are not the caller's, loaded or not.
  const FlowRequest pairSlots{kFlowSlots, kFlowSlots + 1, &out};
  EXPECT_THROW(flow.compute(std::span(&pairSlots, 1)), Error);
}

}  // namespace
}  // namespace facsimile::flow
