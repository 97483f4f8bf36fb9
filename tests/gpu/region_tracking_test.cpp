// Region tracking from the project's own flow: the 60-frame synthetic face sequence
// (tests/support/region_sequence.h) run through the GPU flow and the tracker, with
// each fit method. Prints the parameter-recovery errors per region and the worst
// corner error; pins the measured tolerances.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <string>

#include "flow/gpu.h"
#include "motion/region_tracker.h"
#include "support/gpu_test.h"
#include "support/region_sequence.h"
#include "support/test_images.h"

using namespace facsimile;
using namespace facsimile::motion;

namespace {

struct Tracked {
  std::array<double, kRegionCount> translationError{};  // mean |(a0, a3) - truth| per frame, px
  double worstCorner = 0.0;                             // px, over every region and frame
  std::array<double, kRegionCount> regionCorner{};      // px, worst per region
  std::array<double, kRegionCount> regionMean{};        // px, mean over frames and points
};

// The features' motion fades out over this many pixels around them (skin).
constexpr double kFalloff = 8.0;

class RegionTracking : public facsimile::testing::GpuTest {
 protected:
  static void SetUpTestSuite() {
    const ImageF face = facsimile::testing::megamindFace(30);
    script_ = new std::vector<facsimile::testing::RegionStep>(facsimile::testing::expressionScript(60));
    seq_ = new facsimile::testing::RegionSequence(
        facsimile::testing::makeRegionSequence(face, facsimile::testing::megamindRegions(), *script_, kFalloff));
  }
  static void TearDownTestSuite() {
    delete seq_;
    delete script_;
  }

  Tracked track(const char* presetName, FitMethod faceMethod, FitMethod method, bool anchored) {
    flow::gpu::GpuFlow flow(facsimile::testing::gpuContext(), flow::preset(presetName));
    TrackerOptions options;
    options.face.method = faceMethod;
    options.features.method = method;
    RegionTracker tracker(seq_->truth[0], seq_->frames[0].width, seq_->frames[0].height, options);
    Tracked out;
    flow::FlowField field, fromFirst;
    for (size_t t = 0; t < script_->size(); ++t) {
      flow.compute(seq_->frames[t], seq_->frames[t + 1], field);
      if (anchored) {
        flow.compute(seq_->frames[0], seq_->frames[t + 1], fromFirst);
        tracker.step(field.flow, &field.covariance, fromFirst.flow, &fromFirst.covariance);
      } else {
        tracker.step(field.flow, &field.covariance);
      }
      for (RegionId id : kRegions) {
        const MotionParams& want = id == RegionId::Face ? (*script_)[t].face : (*script_)[t].own[static_cast<int>(id)];
        const MotionParams& got = tracker.fit(id).params;
        out.translationError[static_cast<int>(id)] +=
            std::hypot(got.a[0] - want.a[0], got.a[3] - want.a[3]) / static_cast<double>(script_->size());
        const size_t points = tracker.regions()[id].size();
        for (size_t i = 0; i < points; ++i) {
          const Point& a = tracker.regions()[id][i];
          const Point& b = seq_->truth[t + 1][id][i];
          const double error = std::hypot(a.x - b.x, a.y - b.y);
          out.worstCorner = std::max(out.worstCorner, error);
          out.regionCorner[static_cast<int>(id)] = std::max(out.regionCorner[static_cast<int>(id)], error);
          out.regionMean[static_cast<int>(id)] += error / static_cast<double>(points * script_->size());
        }
      }
    }
    std::printf("%-9s %-13s %-13s %-8s", presetName, std::string(fitMethodName(faceMethod)).c_str(),
                std::string(fitMethodName(method)).c_str(), anchored ? "anchored" : "chained");
    for (double e : out.translationError) std::printf(" %8.4f", e);
    std::printf("   worst corner %.3f px (", out.worstCorner);
    for (double e : out.regionCorner) std::printf(" %.2f", e);
    std::printf(")  mean (");
    for (double e : out.regionMean) std::printf(" %.2f", e);
    std::printf(")\n");
    return out;
  }

  static std::vector<facsimile::testing::RegionStep>* script_;
  static facsimile::testing::RegionSequence* seq_;
};

std::vector<facsimile::testing::RegionStep>* RegionTracking::script_ = nullptr;
facsimile::testing::RegionSequence* RegionTracking::seq_ = nullptr;

}  // namespace

// Measured (facsimile preset, robust face, least-squares features, anchored), over
// 60 frames: the quadrilaterals' corners stay within 1 px — face 0.23 px, eyes 0.73
// and 0.52 at worst. The masks' outline points are within 0.35-0.51 px on average,
// but a brow's outer end reaches 1.58 px and the mouth's 1.13: thin regions of
// smooth skin and one dark line, whose motion the flow's 7×7 window spreads into
// the skin around, and whose curvature then swings the ends. Frame-to-frame chaining
// alone drifts to 7-17 px. FACSIMILE_TRACKING_MATRIX=1 prints every combination of
// fit methods, chained and anchored, and the paper preset.
TEST_F(RegionTracking, FollowsTheScriptWithEachFitMethod) {
  std::printf("preset    face fit      feature fit   tracking   mean |translation error| per frame (px): face eye_l "
              "eye_r brow_l brow_r mouth\n");
  const TrackerOptions defaults;
  if (std::getenv("FACSIMILE_TRACKING_MATRIX")) {
    const FitMethod methods[] = {FitMethod::LeastSquares, FitMethod::Weighted, FitMethod::Robust};
    for (FitMethod method : methods) track("facsimile", method, method, false);
    for (FitMethod face : methods)
      for (FitMethod features : methods) track("facsimile", face, features, true);
    track("paper", FitMethod::LeastSquares, FitMethod::LeastSquares, true);
  } else {
    const Tracked chained = track("facsimile", defaults.face.method, defaults.features.method, false);
    EXPECT_GT(chained.worstCorner, 5.0);  // why the tracker anchors
    // The paper preset's flow is nearly zero (tests/cpu/flow_accuracy_test.cpp), so
    // its errors are the motions themselves: pinned as measured (0.278, 0.003, 0.005,
    // 0.082, 0.079, 0.006 px per frame; 12.0 px worst corner).
    const Tracked paper = track("paper", FitMethod::LeastSquares, FitMethod::LeastSquares, true);
    const double paperBounds[kRegionCount] = {0.33, 0.01, 0.01, 0.10, 0.10, 0.01};
    for (int r = 0; r < kRegionCount; ++r) EXPECT_LE(paper.translationError[r], paperBounds[r]) << r;
  }
  const Tracked t = track("facsimile", defaults.face.method, defaults.features.method, true);
  // Measured: 0.038, 0.037, 0.041, 0.285, 0.230, 0.082 px per frame.
  const double bounds[kRegionCount] = {0.06, 0.06, 0.06, 0.35, 0.30, 0.12};
  for (int r = 0; r < kRegionCount; ++r)
    EXPECT_LE(t.translationError[r], bounds[r]) << regionName(kRegions[r]);
  for (RegionId id : kRegions) {
    const int r = static_cast<int>(id);
    if (isQuad(id)) {
      EXPECT_LE(t.regionCorner[r], id == RegionId::Face ? 0.4 : 1.0) << regionName(id);
    } else {
      EXPECT_LE(t.regionMean[r], 0.6) << regionName(id);
      EXPECT_LE(t.regionCorner[r], 2.0) << regionName(id);  // the brows' ends: see above
    }
  }
}
