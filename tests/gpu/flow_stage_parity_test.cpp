// Stage-by-stage parity of the GPU flow (flow::gpu::StageRunner, one kernel at a time)
// with its CPU twin (flow::cpu), both fed the very same inputs, on real images.
//
// The shaders mirror the CPU reference operation by operation, with `precise` on the
// arithmetic and -ffp-contract=off on the C++ side; stage 1's exp is one function of
// exactly rounded operations shared by both (flowExp2 in flow_shared.h). So on
// lavapipe, where division is correctly rounded too, every stage is bit-exact and is
// held to 0. Each tolerance below also says what another driver may differ by.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "flow/cpu.h"
#include "flow/gpu.h"
#include "flow/metrics.h"
#include "flow/params.h"
#include "flow/roi.h"
#include "support/gpu_test.h"
#include "support/test_images.h"

namespace facsimile::flow {
namespace {

using testing::crop;
using testing::gpuContext;

// lavapipe rounds division exactly, so there every stage must match the CPU bit for bit.
bool exactDevice() { return gpuContext().info().isLavapipe(); }

constexpr double kPi = 3.14159265358979323846;

// Prints what was measured, so that the numbers in the project notes can be refreshed
// from a test log (ctest --output-on-failure -V).
Difference measure(const std::string& what, const ImageF& gpu, const ImageF& cpu) {
  const Difference d = compareImages(gpu, cpu);
  std::printf("[parity] %-52s max %.3g  mean %.3g\n", what.c_str(), d.maxAbs, d.meanAbs);
  return d;
}

double meanAbs(const ImageF& image) {
  double sum = 0.0;
  for (float v : image.data) sum += std::fabs(v);
  return image.data.empty() ? 0.0 : sum / static_cast<double>(image.data.size());
}

// A smooth, non-trivial flow field with fractional values everywhere: a wave plus an
// expansion of `outward` px at the edges, so that near every border the displacement
// points out of the image and bilinear sampling has to replicate the border.
ImageF smoothFlow(int width, int height, float amplitude, float outward) {
  ImageF flow(width, height, 2);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const double sx = static_cast<double>(x) / std::max(width - 1, 1);
      const double sy = static_cast<double>(y) / std::max(height - 1, 1);
      flow.at(x, y, 0) = static_cast<float>(amplitude * std::sin(2 * kPi * (sx + 0.3 * sy)) + outward * (2 * sx - 1));
      flow.at(x, y, 1) = static_cast<float>(amplitude * std::cos(2 * kPi * (0.7 * sx - sy)) + outward * (2 * sy - 1));
    }
  return flow;
}

FlowParams withOverrides(const char* presetName, const char* overrides) {
  FlowParams params = preset(presetName);
  if (overrides && *overrides) applyOverrides(params, overrides);
  return params;
}

class FlowStageParityTest : public testing::GpuTest {
 protected:
  static void SetUpTestSuite() { runner_ = std::make_unique<gpu::StageRunner>(gpuContext()); }
  static void TearDownTestSuite() { runner_.reset(); }  // before main() destroys the shared context

  struct Images {
    ImageF whale1, whale2, mega30, mega31;
  };
  static gpu::StageRunner& runner() { return *runner_; }
  // Loaded on first use, inside a test, so that a missing file fails that test with
  // the install hint of test_images.h.
  static const Images& images() {
    static const Images loaded{testing::opencvImage("rubberwhale1.png"), testing::opencvImage("rubberwhale2.png"),
                               testing::megamindFrame(30), testing::megamindFrame(31)};
    return loaded;
  }

  // A pair of 160×120 windows over textured parts of two consecutive frames: large
  // enough for every border case and real texture, small enough to keep stage 1 fast.
  struct Pair {
    std::string name;
    ImageF frame1, frame2;
  };
  static std::vector<Pair> correlationPairs() {
    return {{"rubberwhale1/2", crop(images().whale1, 200, 150, 160, 120), crop(images().whale2, 200, 150, 160, 120)},
            {"megamind 30/31", crop(images().mega30, 280, 120, 160, 120), crop(images().mega31, 280, 120, 160, 120)}};
  }

 private:
  static inline std::unique_ptr<gpu::StageRunner> runner_;
};

// --- Band-pass: four separable Gaussian passes of + and * in the CPU's order --------
// Tolerance: 0 (bit-exact). Nothing in the shader can round differently from the CPU.

TEST_F(FlowStageParityTest, BandpassIsBitExact) {
  const struct {
    const char* name;
    ImageF image;
  } inputs[] = {
      {"rubberwhale1 584x388", images().whale1},
      {"megamind frame 30 720x528", images().mega30},
      {"rubberwhale1 crop 37x23", crop(images().whale1, 101, 57, 37, 23)},
      // Narrower than the facsimile kernel (radius 5): every tap of a row clamps.
      {"megamind crop 5x4", crop(images().mega30, 300, 200, 5, 4)},
  };
  for (const char* presetName : {"paper", "facsimile"}) {
    const FlowParams params = preset(presetName);
    for (const auto& input : inputs) {
      SCOPED_TRACE(std::string(presetName) + ", " + input.name);
      const ImageF cpu = cpu::bandpass(input.image, params);
      const ImageF gpu = runner().bandpass(input.image, params);
      ASSERT_TRUE(gpu.sameShape(cpu));
      ASSERT_GT(meanAbs(cpu), 0.1) << "the band-pass of a real image should not be flat";
      EXPECT_EQ(measure(std::string("bandpass ") + presetName + " " + input.name, gpu, cpu).maxAbs, 0.0);
    }
  }
}

// A cropped pyramid level's band-pass is computed on its region alone (and L1 within
// the radius around it): it must be the whole image's band-pass there, bit for bit,
// wherever the region lies — inside, on each edge and corner, narrower than the kernel,
// and all of the image.
TEST_F(FlowStageParityTest, RegionBandpassIsTheWholeImagesThere) {
  const ImageF& image = images().mega30;  // 720×528
  const Roi regions[] = {{200, 120, 290, 294}, {0, 0, 160, 100},   {600, 400, 120, 128}, {0, 300, 33, 228},
                         {715, 10, 5, 200},    {3, 523, 400, 5},   {0, 0, 720, 528},     {357, 261, 1, 1}};
  for (const char* presetName : {"paper", "facsimile"}) {
    const FlowParams params = preset(presetName);
    const ImageF whole = cpu::bandpass(image, params);
    for (const Roi& region : regions) {
      const std::string what = std::string("bandpass ") + presetName + " region " + std::to_string(region.width) +
                               "x" + std::to_string(region.height) + "+" + std::to_string(region.x) + "+" +
                               std::to_string(region.y);
      SCOPED_TRACE(what);
      ImageF expected;
      cropImage(whole, region, expected);
      const ImageF gpu = runner().bandpass(image, region, params);
      ASSERT_TRUE(gpu.sameShape(expected));
      EXPECT_EQ(measure(what, gpu, expected).maxAbs, 0.0);
    }
  }
  EXPECT_THROW(runner().bandpass(image, Roi{700, 0, 30, 10}, preset("paper")), Error);
}

// --- Downsample, warp, upsample --------------------------------------------------------
// These stages use only + - *, floor and clamps, in the same order as the CPU: 0 on
// lavapipe; 1e-5 (grey levels or px) elsewhere, for a driver that rounds differently.
double resampleTolerance() { return exactDevice() ? 0.0 : 1e-5; }

TEST_F(FlowStageParityTest, DownsampleMatches) {
  const struct {
    const char* name;
    ImageF image;
  } inputs[] = {
      {"rubberwhale1 584x388", images().whale1},
      {"megamind frame 30 720x528", images().mega30},
      {"rubberwhale1 crop 37x23 (odd: ceil halves)", crop(images().whale1, 101, 57, 37, 23)},
      {"megamind crop 3x2", crop(images().mega30, 300, 200, 3, 2)},
      {"band-passed rubberwhale1 (signed values)", cpu::bandpass(images().whale1, preset("paper"))},
  };
  for (const auto& input : inputs) {
    SCOPED_TRACE(input.name);
    const ImageF cpu = cpu::downsample(input.image);
    const ImageF gpu = runner().downsample(input.image);
    ASSERT_EQ(gpu.width, (input.image.width + 1) / 2);
    ASSERT_EQ(gpu.height, (input.image.height + 1) / 2);
    ASSERT_TRUE(gpu.sameShape(cpu));
    EXPECT_LE(measure(std::string("downsample ") + input.name, gpu, cpu).maxAbs, resampleTolerance());
  }
}

TEST_F(FlowStageParityTest, WarpMatchesWithDisplacementsOutOfTheImage) {
  const struct {
    const char* name;
    ImageF image;
  } inputs[] = {
      {"rubberwhale1 584x388", images().whale1},
      {"band-passed megamind crop 160x120", cpu::bandpass(crop(images().mega30, 280, 120, 160, 120), preset("paper"))},
      {"rubberwhale1 crop 37x23", crop(images().whale1, 101, 57, 37, 23)},
  };
  for (const auto& input : inputs) {
    SCOPED_TRACE(input.name);
    const int w = input.image.width, h = input.image.height;
    // Up to ±4.5 px of wave and 6 px outward at the edges.
    const ImageF flow = smoothFlow(w, h, 4.5f, 6.0f);
    int outside = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const float sx = static_cast<float>(x) + flow.at(x, y, 0), sy = static_cast<float>(y) + flow.at(x, y, 1);
        outside += (sx < 0 || sy < 0 || sx > static_cast<float>(w - 1) || sy > static_cast<float>(h - 1)) ? 1 : 0;
      }
    ASSERT_GT(outside, (w + h) / 2) << "the test field should send samples past every border";

    const ImageF cpu = cpu::warp(input.image, flow);
    const ImageF gpu = runner().warp(input.image, flow);
    ASSERT_TRUE(gpu.sameShape(cpu));
    ASSERT_GT(compareImages(cpu, input.image).meanAbs, 0.1) << "the warp should move the image";
    EXPECT_LE(measure(std::string("warp ") + input.name, gpu, cpu).maxAbs, resampleTolerance());
  }
}

TEST_F(FlowStageParityTest, UpsampleMatches) {
  const struct {
    int coarseWidth, coarseHeight, width, height;
  } sizes[] = {
      {292, 194, 584, 388},  // an even pyramid step
      {19, 12, 37, 23},      // odd: the last fine column and row sample past the coarse edge
      {19, 12, 38, 24},
      {1, 1, 2, 1},
  };
  for (const auto& s : sizes) {
    const std::string name = std::to_string(s.coarseWidth) + "x" + std::to_string(s.coarseHeight) + " -> " +
                             std::to_string(s.width) + "x" + std::to_string(s.height);
    SCOPED_TRACE(name);
    const ImageF coarse = smoothFlow(s.coarseWidth, s.coarseHeight, 2.3f, 1.7f);
    const ImageF cpu = cpu::upsample(coarse, s.width, s.height);
    const ImageF gpu = runner().upsample(coarse, s.width, s.height);
    ASSERT_EQ(gpu.channels, 2);
    ASSERT_TRUE(gpu.sameShape(cpu));
    ASSERT_GT(meanAbs(cpu), 0.5);
    EXPECT_LE(measure("upsample " + name, gpu, cpu).maxAbs, resampleTolerance());
  }
}

// The flow between two flows out of one frame (a track's chained step flow): two
// translations give their difference exactly; smooth fields that sample past every
// border match the CPU bit for bit on lavapipe.
TEST_F(FlowStageParityTest, FlowBetweenMatches) {
  ImageF toFrom(40, 30, 2), toTo(40, 30, 2);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) {
      toFrom.at(x, y, 0) = 1.5f, toFrom.at(x, y, 1) = -2.0f;
      toTo.at(x, y, 0) = 4.0f, toTo.at(x, y, 1) = 1.0f;
    }
  const ImageF translated = runner().between(toFrom, toTo);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) {
      ASSERT_EQ(translated.at(x, y, 0), 2.5f) << x << "," << y;
      ASSERT_EQ(translated.at(x, y, 1), 3.0f) << x << "," << y;
    }
  for (auto [w, h] : {std::pair{287, 292}, {37, 23}, {1, 1}}) {
    const std::string name = "flow between " + std::to_string(w) + "x" + std::to_string(h);
    SCOPED_TRACE(name);
    const ImageF a = smoothFlow(w, h, 4.5f, 6.0f), b = smoothFlow(w, h, 2.0f, -3.0f);
    const ImageF cpu = cpu::flowBetween(a, b);
    const ImageF gpu = runner().between(a, b);
    ASSERT_TRUE(gpu.sameShape(cpu));
    EXPECT_LE(measure(name, gpu, cpu).maxAbs, resampleTolerance());
  }
}

// The kernels that start a level's warp: each output as upsample (or the flow
// between) and then warp give it, on a real image with samples past every border.
TEST_F(FlowStageParityTest, FusedWarpsMatchTheirTwoStages) {
  const ImageF src = cpu::bandpass(crop(images().mega30, 280, 120, 147, 95), preset("facsimile"));
  const int w = src.width, h = src.height;
  {
    const ImageF coarse = smoothFlow(80, 52, 2.3f, 1.7f);  // a cropped level inside a whole coarser one
    const float offsetX = 3.0f, offsetY = 1.5f;
    const ImageF flow = cpu::upsample(coarse, w, h, offsetX, offsetY);
    const ImageF warped = cpu::warp(src, flow);
    const auto [gpuFlow, gpuWarped] = runner().upsampleWarp(coarse, src, offsetX, offsetY);
    ASSERT_TRUE(gpuFlow.sameShape(flow));
    ASSERT_TRUE(gpuWarped.sameShape(warped));
    ASSERT_GT(compareImages(warped, src).meanAbs, 0.1) << "the warp should move the image";
    EXPECT_LE(measure("upsample + warp: flow", gpuFlow, flow).maxAbs, resampleTolerance());
    EXPECT_LE(measure("upsample + warp: warped", gpuWarped, warped).maxAbs, resampleTolerance());
  }
  {
    const ImageF toFrom = smoothFlow(w, h, 4.5f, 6.0f), toTo = smoothFlow(w, h, 2.0f, -3.0f);
    const ImageF start = cpu::flowBetween(toFrom, toTo);
    const ImageF warped = cpu::warp(src, start);
    const auto [gpuStart, gpuWarped] = runner().betweenWarp(toFrom, toTo, src);
    ASSERT_TRUE(gpuStart.sameShape(start));
    ASSERT_TRUE(gpuWarped.sameShape(warped));
    ASSERT_GT(compareImages(warped, src).meanAbs, 0.1) << "the warp should move the image";
    EXPECT_LE(measure("between + warp: flow", gpuStart, start).maxAbs, resampleTolerance());
    EXPECT_LE(measure("between + warp: warped", gpuWarped, warped).maxAbs, resampleTolerance());
  }
}

// --- Stage 1, correlation (eq. 12-15) ------------------------------------------------
// The energies Ec are sums of products in the CPU's order and the responses go through
// the shared flowExp2: bit-exact on lavapipe (0). Before it, GLSL's exp differed
// from libm's by ulps (measured Ucc 4.6e-6 px, Scc 1.7e-5 px² at N = 6). Elsewhere a
// driver's division may round differently, so there the tolerance is 1e-4 px and
// 1e-4 px² at N = 4, scaled by N/4 and (N/4)² (Ucc lies in [-N, N], Scc in [0, N²]).
double uccTolerance(const FlowParams& p) { return exactDevice() ? 0.0 : 1e-4 * p.N / 4.0; }
double sccTolerance(const FlowParams& p) { return exactDevice() ? 0.0 : 1e-4 * (p.N / 4.0) * (p.N / 4.0); }

TEST_F(FlowStageParityTest, CorrelateMatchesForEveryResponse) {
  const struct {
    const char* name;
    const char* preset;
    const char* overrides;
  } configs[] = {
      {"fixed k=1e-4 (paper)", "paper", ""},
      {"fixed k=0.05", "paper", "k=0.05"},
      {"singh", "paper", "response=singh"},
      {"relative (facsimile)", "facsimile", ""},
      {"relative noise=1 n=2 N=6", "facsimile", "noise=1,n=2,N=6"},
  };
  for (const auto& pair : correlationPairs()) {
    for (const auto& config : configs) {
      const FlowParams params = withOverrides(config.preset, config.overrides);
      const ImageF bp1 = cpu::bandpass(pair.frame1, params);
      const ImageF bp2 = cpu::bandpass(pair.frame2, params);
      // With a prior, bp2 is warped by it first, as the coarse-to-fine pipeline does.
      const ImageF prior = smoothFlow(bp1.width, bp1.height, 1.2f, 0.8f);
      const ImageF warped = cpu::warp(bp2, prior);
      for (const bool withPrior : {false, true}) {
        const std::string name = pair.name + ", " + config.name + (withPrior ? ", prior" : "");
        SCOPED_TRACE(name);
        const ImageF& second = withPrior ? warped : bp2;
        const ImageF* priorFlow = withPrior ? &prior : nullptr;
        const Correlation cpu = cpu::correlate(bp1, second, priorFlow, params);
        const Correlation gpu = runner().correlate(bp1, second, priorFlow, params);
        ASSERT_TRUE(gpu.ucc.sameShape(cpu.ucc));
        ASSERT_TRUE(gpu.scc.sameShape(cpu.scc));
        // The estimates must be informative for the comparison to mean anything.
        const double residual = withPrior ? compareImages(cpu.ucc, prior).meanAbs : meanAbs(cpu.ucc);
        ASSERT_GT(residual, 1e-3) << "stage 1 should estimate some motion here";
        ASSERT_GT(meanAbs(cpu.scc), 1e-3) << "a degenerate (zero) covariance everywhere";
        EXPECT_LE(measure("correlate ucc " + name, gpu.ucc, cpu.ucc).maxAbs, uccTolerance(params));
        EXPECT_LE(measure("correlate scc " + name, gpu.scc, cpu.scc).maxAbs, sccTolerance(params));
      }
    }
  }
}

// --- Stage 2, propagation (eq. 16-21) -------------------------------------------------
// Each Jacobi step is products and sums in the CPU's order plus one division (the
// 2×2 inverse's 1/det), which a driver may evaluate less exactly. On
// lavapipe division is correctly rounded and the stage is bit-exact (0 for every K and
// mask); on another driver 1e-4 px and 1e-4 px² leave room for an ulp per division.
// It cannot be looser: the 2×2 inverse at edge pixels is ill-conditioned (up to ~8e3,
// see flow_parity_test), so an ulp there already costs ~1e-5.
double flowTolerance() { return exactDevice() ? 0.0 : 1e-4; }        // px
double covarianceTolerance() { return exactDevice() ? 0.0 : 1e-4; }  // px²

TEST_F(FlowStageParityTest, PropagateMatchesForIterationsAndMask) {
  const auto pairs = correlationPairs();
  const struct {
    const char* name;
    const char* preset;
    const char* overrides;
  } sources[] = {
      {"paper k=0.05", "paper", "k=0.05"},
      {"facsimile", "facsimile", ""},
  };
  for (const auto& source : sources) {
    const FlowParams base = withOverrides(source.preset, source.overrides);
    const Correlation correlation =
        cpu::correlate(cpu::bandpass(pairs[0].frame1, base), cpu::bandpass(pairs[0].frame2, base), nullptr, base);
    for (const int iterations : {0, 1, 3, 40}) {
      for (const bool centre : {true, false}) {
        FlowParams params = base;
        params.iterations = iterations;
        params.maskCentre = centre;
        const std::string name =
            std::string(source.name) + ", K=" + std::to_string(iterations) + (centre ? ", centre" : ", no centre");
        SCOPED_TRACE(name);
        const FlowField cpu = cpu::propagate(correlation, params);
        const FlowField gpu = runner().propagate(correlation, params);
        ASSERT_TRUE(gpu.flow.sameShape(cpu.flow));
        ASSERT_TRUE(gpu.covariance.sameShape(cpu.covariance));
        if (iterations > 0) {
          ASSERT_GT(compareImages(cpu.flow, correlation.ucc).meanAbs, 1e-3) << "propagation should change the flow";
        }
        EXPECT_LE(measure("propagate flow " + name, gpu.flow, cpu.flow).maxAbs, flowTolerance());
        EXPECT_LE(measure("propagate covariance " + name, gpu.covariance, cpu.covariance).maxAbs, covarianceTolerance());
      }
    }
  }
}

}  // namespace
}  // namespace facsimile::flow
