// Whole-pipeline parity: flow::gpu::GpuFlow (every stage chained coarse to fine in one
// submit) against flow::cpu::computeFlow on real frame pairs, for each preset; plus
// GpuFlow's reuse across frame sizes and its refusal of frames it cannot work on.
//
// Tolerances: every stage is bit-exact on lavapipe (flow_stage_parity_test), and
// GpuFlow is exactly the chain of its stages (GpuFlowIsTheChainOfItsStages), so on
// lavapipe the whole pipeline must match the CPU bit for bit, every preset, every pair.
// On another driver division may round differently by an ulp, and stage 2's 2×2
// inverse at edge pixels (aperture problem: Scc and Sn both nearly rank one) is
// ill-conditioned — up to |S| / 2ε ≈ 8e3 — while the pyramid feeds each level's flow to
// the next level's warp. Before stage 1's exp was shared by both backends (flowExp2), a
// few ulps there grew to 1.86e-3 px on basketball with the facsimile preset and to
// 9.9e-3 px with warps=2, at single pixels (mean 5e-6 px). So elsewhere the tolerances
// below are the requirement, 1e-3 px, with the covariance and trace bounds they imply.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/error.h"
#include "flow/cpu.h"
#include "flow/gpu.h"
#include "flow/metrics.h"
#include "flow/params.h"
#include "flow/pyramid.h"
#include "support/gpu_test.h"
#include "support/test_images.h"

namespace facsimile::flow {
namespace {

using testing::crop;
using testing::gpuContext;

constexpr double kFlowRequirement = 1e-3;  // px: the GPU backend's parity requirement

struct Tolerances {
  double flow;        // px, final U
  double covariance;  // px², final (Scc⁻¹ + Sn⁻¹)⁻¹
  double traceUcc;    // px, last stage-1 result at full resolution
  double traceScc;    // px²
};

// On lavapipe: bit-exact.
constexpr Tolerances kExact{0.0, 0.0, 0.0, 0.0};
// Elsewhere, one level, K = 3: stage 1's inputs are bit-exact band-passes, so the
// trace's correlation gets stage 1's own bound (1e-4); the final flow must meet the
// requirement; the covariance inherits eq. 21's conditioning (1e-2 px² on entries up
// to 16 px²).
constexpr Tolerances kSingleLevel{kFlowRequirement, 1e-2, 1e-4, 1e-4};
// The paper's k = 1e-4 gives a flow of only ~5e-3 px, which a 1e-3 px bound would not
// distinguish from zero; its responses are flat, hence well conditioned: 1e-5 px.
constexpr Tolerances kPaper{1e-5, 1e-2, 1e-4, 1e-4};
// Three levels, 40 iterations: the trace's correlation is computed around the
// upsampled coarse flow, so it carries the coarse levels' difference.
constexpr Tolerances kPyramid{kFlowRequirement, 1e-2, 1e-3, 5e-3};

bool exactDevice() { return gpuContext().info().isLavapipe(); }

Difference measure(const std::string& what, const ImageF& gpu, const ImageF& cpu) {
  const Difference d = compareImages(gpu, cpu);
  std::printf("[parity] %-52s max %.3g  mean %.3g\n", what.c_str(), d.maxAbs, d.meanAbs);
  return d;
}

struct FramePair {
  std::string name;
  ImageF frame1, frame2;
};

struct PresetCase {
  const char* name;
  const char* preset;
  const char* overrides;
  double minMeanFlow;  // mean |U| (px) the CPU flow must exceed for the check to mean something
  Tolerances tolerances;
};

FlowParams paramsOf(const PresetCase& c) {
  FlowParams params = preset(c.preset);
  if (*c.overrides) applyOverrides(params, c.overrides);
  return params;
}

class FlowParityTest : public testing::GpuTest {
 protected:
  // Loaded on first use, inside a test, so that a missing file fails that test with
  // the install hint of test_images.h.
  static const std::vector<FramePair>& pairs() {
    static const std::vector<FramePair> loaded{
        {"rubberwhale1/2 584x388", testing::opencvImage("rubberwhale1.png"), testing::opencvImage("rubberwhale2.png")},
        {"basketball1/2 640x480", testing::opencvImage("basketball1.png"), testing::opencvImage("basketball2.png")},
        // The 440×330 face window keeps the binary's CPU reference within budget.
        {"megamind face 30/31 440x330", testing::megamindFace(30), testing::megamindFace(31)},
        {"megamind face 100/101 440x330", testing::megamindFace(100), testing::megamindFace(101)}};
    return loaded;
  }

  // Runs both backends on every pair and checks the result and the trace.
  static void checkPreset(const PresetCase& c) {
    const FlowParams params = paramsOf(c);
    gpu::GpuFlow gpuFlow(gpuContext(), params);  // one instance across pairs of different sizes
    for (const FramePair& pair : pairs()) {
      const std::string name = std::string(c.name) + ", " + pair.name;
      SCOPED_TRACE(name);
      const Tolerances& tol = exactDevice() ? kExact : c.tolerances;
      FlowTrace cpuTrace, gpuTrace;
      const FlowField cpu = cpu::computeFlow(pair.frame1, pair.frame2, params, &cpuTrace);
      const FlowField gpu = gpuFlow.compute(pair.frame1, pair.frame2, &gpuTrace);
      ASSERT_TRUE(gpu.flow.sameShape(cpu.flow));
      ASSERT_TRUE(gpu.covariance.sameShape(cpu.covariance));

      const double meanFlow = flowStats(cpu.flow).meanMagnitude;
      std::printf("[parity] %-52s mean |U| %.3g px\n", name.c_str(), meanFlow);
      EXPECT_GT(meanFlow, c.minMeanFlow) << "the flow is too close to zero for a meaningful comparison";

      const Difference flow = measure("flow " + name, gpu.flow, cpu.flow);
      EXPECT_LE(flow.maxAbs, tol.flow);
      EXPECT_LE(measure("covariance " + name, gpu.covariance, cpu.covariance).maxAbs, tol.covariance);
      // Band-pass is bit-exact stage by stage, and the pipeline feeds it the frames as given.
      EXPECT_EQ(measure("trace bandpass1 " + name, gpuTrace.bandpass1, cpuTrace.bandpass1).maxAbs, 0.0);
      EXPECT_EQ(measure("trace bandpass2 " + name, gpuTrace.bandpass2, cpuTrace.bandpass2).maxAbs, 0.0);
      EXPECT_LE(measure("trace ucc " + name, gpuTrace.correlation.ucc, cpuTrace.correlation.ucc).maxAbs, tol.traceUcc);
      EXPECT_LE(measure("trace scc " + name, gpuTrace.correlation.scc, cpuTrace.correlation.scc).maxAbs, tol.traceScc);
    }
  }
};

// The paper's k = 1e-4 leaves the responses almost flat, so its flow is tiny
// (measured mean |U| 3e-3 to 7e-3 px): not zero, which the threshold checks.
TEST_F(FlowParityTest, PaperPreset) {
  checkPreset({"paper", "paper", "", 0.002, kPaper});
}

// k = 0.05 sharpens the responses: real, non-zero flow (mean |U| 0.2-0.5 px), so that
// a 1e-3 px bound is a statement about the motion estimate, not about zeros.
TEST_F(FlowParityTest, PaperPresetWithSharpResponse) {
  checkPreset({"paper k=0.05", "paper", "k=0.05", 0.05, kSingleLevel});
}

TEST_F(FlowParityTest, FacsimilePreset) {
  checkPreset({"facsimile", "facsimile", "", 0.05, kPyramid});
}

// Issue 21: κ = 1000 makes the responses one sharp peak and ε = 1e-6 leaves eq. 21's
// inverse no margin: rounding left Scc and Sn not positive semi-definite, the CPU
// flow went NaN (and its warp crashed) and the GPU's silently so. Both backends now
// bound each covariance's off-diagonal and eq. 21's determinant, and check that what
// they produce is finite (computeFlow and compute throw otherwise).
TEST_F(FlowParityTest, ASharpResponseWithATinyEpsilon) {
  checkPreset({"facsimile kappa=1000 eps=1e-6", "facsimile", "kappa=1000,eps=1e-6", 0.05, kPyramid});
}

// GpuFlow records every stage into one command buffer, with its own buffers, barriers
// and ping-pong; StageRunner runs each stage alone. Chained by hand in the order of
// cpu::computeFlow, the stages must give GpuFlow's answer bit for bit — so whatever
// GpuFlow differs from the CPU by is the stages' rounding, never the orchestration
// (a missing barrier, a wrong buffer, a wrong level size). Also covers the paths the
// presets do not take: several warps per level, and K = 0.
TEST_F(FlowParityTest, GpuFlowIsTheChainOfItsStages) {
  gpu::StageRunner runner(gpuContext());
  const ImageF a = crop(pairs()[2].frame1, 100, 80, 181, 133), b = crop(pairs()[2].frame2, 100, 80, 181, 133);
  for (const char* overrides : {"", "warps=2", "iterations=0,levels=2", "levels=1,response=singh", "iterations=2,coarse_iterations=7"}) {
    SCOPED_TRACE(std::string("facsimile ") + overrides);
    FlowParams params = preset("facsimile");
    if (*overrides) applyOverrides(params, overrides);

    const auto sizes = pyramidSizes(a.width, a.height, params.levels);
    std::vector<ImageF> bp1, bp2;
    ImageF level1 = a, level2 = b;
    for (size_t l = 0; l < sizes.size(); ++l) {
      if (l > 0) {
        level1 = runner.downsample(level1);
        level2 = runner.downsample(level2);
      }
      bp1.push_back(runner.bandpass(level1, params));
      bp2.push_back(runner.bandpass(level2, params));
    }
    FlowField chained;
    Correlation correlation;
    for (int l = params.levels - 1; l >= 0; --l) {
      if (!chained.flow.empty()) chained.flow = runner.upsample(chained.flow, sizes[l].width, sizes[l].height);
      const FlowParams at = levelParams(params, l);
      for (int pass = 0; pass < params.warps; ++pass) {
        correlation = chained.flow.empty()
                          ? runner.correlate(bp1[l], bp2[l], nullptr, at)
                          : runner.correlate(bp1[l], runner.warp(bp2[l], chained.flow), &chained.flow, at);
        chained = runner.propagate(correlation, at);
      }
    }

    gpu::GpuFlow gpuFlow(gpuContext(), params);
    FlowTrace trace;
    const FlowField whole = gpuFlow.compute(a, b, &trace);
    EXPECT_EQ(compareImages(whole.flow, chained.flow).maxAbs, 0.0);
    EXPECT_EQ(compareImages(whole.covariance, chained.covariance).maxAbs, 0.0);
    EXPECT_EQ(compareImages(trace.bandpass1, bp1[0]).maxAbs, 0.0);
    EXPECT_EQ(compareImages(trace.bandpass2, bp2[0]).maxAbs, 0.0);
    EXPECT_EQ(compareImages(trace.correlation.ucc, correlation.ucc).maxAbs, 0.0);
    EXPECT_EQ(compareImages(trace.correlation.scc, correlation.scc).maxAbs, 0.0);
    // Not trivially equal: the flow moves, and the CPU agrees with it (bit for bit on
    // lavapipe, within the requirement elsewhere).
    EXPECT_GT(flowStats(whole.flow).meanMagnitude, 0.05);
    EXPECT_LE(measure(std::string("flow chain vs cpu, facsimile ") + overrides, whole.flow,
                      cpu::computeFlow(a, b, params).flow)
                  .maxAbs,
              exactDevice() ? 0.0 : kFlowRequirement);
  }
}

// At exactly minimumFrameSide() every window and kernel reaches past the border at
// the coarsest level: the replicate-border paths of every stage at once.
TEST_F(FlowParityTest, SmallestFramesMatch) {
  const ImageF& whale1 = pairs()[0].frame1;
  const ImageF& whale2 = pairs()[0].frame2;
  for (const char* presetName : {"paper", "facsimile"}) {
    const FlowParams params = preset(presetName);
    const int side = minimumFrameSide(params);
    SCOPED_TRACE(std::string(presetName) + ", " + std::to_string(side) + "x" + std::to_string(side));
    const ImageF a = crop(whale1, 250, 160, side, side), b = crop(whale2, 250, 160, side, side);
    gpu::GpuFlow gpuFlow(gpuContext(), params);
    const FlowField cpu = cpu::computeFlow(a, b, params);
    const FlowField gpu = gpuFlow.compute(a, b);
    EXPECT_LE(measure(std::string("flow smallest ") + presetName, gpu.flow, cpu.flow).maxAbs,
              exactDevice() ? 0.0 : kFlowRequirement);
    EXPECT_LE(measure(std::string("covariance smallest ") + presetName, gpu.covariance, cpu.covariance).maxAbs,
              exactDevice() ? 0.0 : kSingleLevel.covariance);
  }
}

// A GpuFlow reallocates its buffers when the frame size changes; the answer must not
// depend on what it computed before. Same kernels, same inputs: bit-identical.
TEST_F(FlowParityTest, ReuseAcrossFrameSizesMatchesAFreshInstance) {
  const FlowParams params = preset("facsimile");  // three levels: every level's buffers change
  const ImageF& whale1 = pairs()[0].frame1;
  const ImageF& whale2 = pairs()[0].frame2;
  const ImageF big1 = crop(whale1, 150, 100, 200, 160), big2 = crop(whale2, 150, 100, 200, 160);
  const ImageF small1 = crop(whale1, 300, 200, 131, 97), small2 = crop(whale2, 300, 200, 131, 97);

  gpu::GpuFlow reused(gpuContext(), params);
  const FlowField bigFirst = reused.compute(big1, big2);
  const FlowField smallAfter = reused.compute(small1, small2);
  const FlowField bigAgain = reused.compute(big1, big2);

  gpu::GpuFlow freshSmall(gpuContext(), params);
  const FlowField smallFresh = freshSmall.compute(small1, small2);
  ASSERT_TRUE(smallAfter.flow.sameShape(smallFresh.flow));
  EXPECT_EQ(compareImages(smallAfter.flow, smallFresh.flow).maxAbs, 0.0);
  EXPECT_EQ(compareImages(smallAfter.covariance, smallFresh.covariance).maxAbs, 0.0);
  ASSERT_TRUE(bigAgain.flow.sameShape(bigFirst.flow));
  EXPECT_EQ(compareImages(bigAgain.flow, bigFirst.flow).maxAbs, 0.0);
  EXPECT_EQ(compareImages(bigAgain.covariance, bigFirst.covariance).maxAbs, 0.0);
  // And both are the CPU's answer, so "identical" is not "identically wrong".
  EXPECT_LE(compareImages(smallAfter.flow, cpu::computeFlow(small1, small2, params).flow).maxAbs,
            exactDevice() ? 0.0 : kFlowRequirement);
}

TEST_F(FlowParityTest, RefusesFramesOfDifferentSizes) {
  gpu::GpuFlow gpuFlow(gpuContext(), preset("paper"));
  const ImageF a = crop(pairs()[0].frame1, 0, 0, 64, 48), b = crop(pairs()[0].frame2, 0, 0, 64, 47);
  try {
    gpuFlow.compute(a, b);
    FAIL() << "frames of 64x48 and 64x47 were accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("64x48"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("64x47"), std::string::npos) << e.what();
  }
}

TEST_F(FlowParityTest, RefusesFramesTooSmall) {
  for (const char* presetName : {"paper", "facsimile"}) {
    SCOPED_TRACE(presetName);
    const FlowParams params = preset(presetName);
    const int side = minimumFrameSide(params);
    gpu::GpuFlow gpuFlow(gpuContext(), params);
    // One pixel short in either direction.
    for (const auto& [w, h] : {std::pair{side - 1, side + 20}, std::pair{side + 20, side - 1}}) {
      const ImageF a = crop(pairs()[0].frame1, 0, 0, w, h), b = crop(pairs()[0].frame2, 0, 0, w, h);
      EXPECT_THROW(gpuFlow.compute(a, b), InputError) << w << "x" << h;
    }
    // After refusing, the same instance still works at the smallest accepted size.
    const ImageF a = crop(pairs()[0].frame1, 0, 0, side, side), b = crop(pairs()[0].frame2, 0, 0, side, side);
    EXPECT_NO_THROW(gpuFlow.compute(a, b));
  }
}

TEST_F(FlowParityTest, RefusesColourFrames) {
  gpu::GpuFlow gpuFlow(gpuContext(), preset("paper"));
  const ImageF colour(64, 48, 3, 100.0f);
  EXPECT_THROW(gpuFlow.compute(colour, colour), InputError);
}

}  // namespace
}  // namespace facsimile::flow
