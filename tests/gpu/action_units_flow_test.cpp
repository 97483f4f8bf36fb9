// The AU pipeline on the project's own flow: the synthetic brow raise, eye closure
// and smile of tests/cpu/action_units_test.cpp (there on exact flow), with elastic
// skin, run through the GPU flow (facsimile preset) and the anchored tracker. The
// driven AUs must rise and the others stay down; the peaks are printed.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <string>

#include "flow/gpu.h"
#include "motion/action_units.h"
#include "support/gpu_test.h"
#include "support/region_sequence.h"
#include "support/test_images.h"

using namespace facsimile;
using namespace facsimile::motion;
using facsimile::testing::RegionStep;

namespace {

constexpr int kNeutral = 10;
constexpr double kFalloff = 8.0;  // px over which a feature's motion fades into the skin

std::vector<RegionStep> script(int active, int hold, void (*expression)(RegionStep&)) {
  return facsimile::testing::heldExpression(kNeutral, active, hold, expression);
}

class ActionUnitsFromFlow : public facsimile::testing::GpuTest {
 protected:
  std::map<std::string, double> peaks(const std::vector<RegionStep>& steps) {
    const ImageF face = facsimile::testing::megamindFace(30);
    const auto seq =
        facsimile::testing::makeRegionSequence(face, facsimile::testing::megamindRegions(), steps, kFalloff);
    flow::gpu::GpuFlow flow(facsimile::testing::gpuContext(), flow::preset("facsimile"));
    RegionTracker tracker(seq.truth[0], face.width, face.height);
    ActionUnitOptions options;
    options.neutralFrames = kNeutral;
    ActionUnitEstimator estimator(seq.truth[0], options);
    std::map<std::string, double> peak;
    flow::FlowField step, fromFirst;
    for (size_t t = 0; t < steps.size(); ++t) {
      flow.compute(seq.frames[t], seq.frames[t + 1], step);
      flow.compute(seq.frames[0], seq.frames[t + 1], fromFirst);
      tracker.step(step.flow, &step.covariance, fromFirst.flow, &fromFirst.covariance);
      estimator.addFrame(tracker.velocities(), tracker.regions());
      for (size_t i = 0; i < actionUnitNames().size(); ++i)
        peak[actionUnitNames()[i]] = std::max(peak[actionUnitNames()[i]], estimator.intensities()[i]);
    }
    for (const auto& [au, value] : peak)
      if (value >= 0.05) std::printf("  %s peak %.2f\n", au.c_str(), value);
    return peak;
  }
};

}  // namespace

TEST_F(ActionUnitsFromFlow, BrowRaiseDrivesAU1AndAU2NotAU4) {
  auto p = peaks(script(15, 10, [](RegionStep& s) {
    for (RegionId id : {RegionId::BrowLeft, RegionId::BrowRight}) s.own[static_cast<int>(id)].a[3] = -0.25;
  }));
  EXPECT_GE(p["AU01"], 1.0);
  EXPECT_GE(p["AU02"], 1.0);
  EXPECT_LT(p["AU04"], 0.5);
  EXPECT_LT(p["AU12"], 1.0);
  EXPECT_LT(p["AU43"], 1.0);
}

TEST_F(ActionUnitsFromFlow, EyeClosureDrivesAU45ThenAU43) {
  auto p = peaks(script(8, 25, [](RegionStep& s) {
    for (RegionId id : {RegionId::EyeLeft, RegionId::EyeRight}) s.own[static_cast<int>(id)].a[5] = -0.05;
  }));
  EXPECT_GE(p["AU45"], 1.0);
  EXPECT_GE(p["AU43"], 1.0);
  EXPECT_LT(p["AU01"], 1.0);
  EXPECT_LT(p["AU12"], 1.0);
}

TEST_F(ActionUnitsFromFlow, SmileDrivesAU12) {
  auto p = peaks(script(15, 10, [](RegionStep& s) {
    MotionParams& m = s.own[static_cast<int>(RegionId::Mouth)];
    m.c = -3e-4;
    m.a[1] = 0.004;
  }));
  EXPECT_GE(p["AU12"], 1.0);
  EXPECT_LT(p["AU15"], 0.5);
  EXPECT_LT(p["AU01"], 1.0);
  EXPECT_LT(p["AU43"], 1.0);
}
