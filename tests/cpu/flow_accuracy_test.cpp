// Flow accuracy against ground truth: real images (a Megamind face crop and
// RubberWhale) warped by known motions — sub-pixel translations, affine and planar
// motions, and translations up to 12 px. The CPU reference runs here (the GPU
// backend equals it bit for bit on lavapipe: tests/gpu/flow_parity_test.cpp), so
// these need no Vulkan device. EPE is the mean end-point error over the frame less an 8-px border.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "flow/cpu.h"
#include "flow/metrics.h"
#include "flow/peers.h"
#include "flow/synthetic.h"
#include "support/test_images.h"

using namespace facsimile;
using namespace facsimile::flow;

namespace {

constexpr int kBorder = 8;

struct Case {
  std::string name;
  Motion motion;
  // Bound on the facsimile preset's EPE for this case (px). Measured values are in
  // the comment beside each case (face / RubberWhale), and in the issue notes.
  double bound;
};

// All motions are about the centre of the 440×330 frame.
std::vector<Case> cases() {
  return {
      {"translation (1.5, -0.7)", Motion::translation(1.5, -0.7), 0.21},    // 0.189 / 0.163
      {"translation (0.3, 0.2)", Motion::translation(0.3, 0.2), 0.21},      // 0.184 / 0.155
      {"translation (-2.6, 1.4)", Motion::translation(-2.6, 1.4), 0.23},    // 0.206 / 0.181
      {"affine", Motion::affine(1.02, 0.01, -0.01, 0.99, 0.8, 0.5, 220, 165), 0.20},              // 0.179 / 0.175
      {"planar", Motion::planar(1.0, 0.0, 0.0, 1.0, 0.5, 0.3, 1e-4, -0.5e-4, 220, 165), 0.26},  // 0.201 / 0.236
      {"translation (7.3, -5.1)", Motion::translation(7.3, -5.1), 0.44},    // 0.230 / 0.395
      {"translation (-11.6, 3.2)", Motion::translation(-11.6, 3.2), 0.47},  // 0.285 / 0.424
  };
}

struct Image {
  std::string name;
  ImageF gray;
};

std::vector<Image> images() {
  return {{"megamind face", facsimile::testing::megamindFace(30)},
          {"rubberwhale", facsimile::testing::crop(facsimile::testing::opencvImage("rubberwhale1.png"), 72, 29, 440, 330)}};
}

}  // namespace

TEST(FlowAccuracy, FacsimilePresetFollowsKnownMotions) {
  const FlowParams params = preset("facsimile");
  const FlowParams paper = preset("paper");
  double sum = 0.0, paperSum = 0.0;
  int count = 0;
  // The paper preset's EPE is printed beside, measured as it is (not bounded here).
  std::printf("%-16s %-26s %9s %9s %9s\n", "image", "motion", "EPE", "DIS med", "paper");
  for (const auto& image : images()) {
    for (const auto& c : cases()) {
      const WarpedPair pair = warpPair(image.gray, c.motion);
      const FlowField result = cpu::computeFlow(pair.frame1, pair.frame2, params);
      const double epe = meanEndpointError(result.flow, pair.truth, kBorder);
      const double dis = meanEndpointError(peers::disMedium(pair.frame1, pair.frame2), pair.truth, kBorder);
      const double paperEpe =
          meanEndpointError(cpu::computeFlow(pair.frame1, pair.frame2, paper).flow, pair.truth, kBorder);
      std::printf("%-16s %-26s %9.3f %9.3f %9.3f\n", image.name.c_str(), c.name.c_str(), epe, dis, paperEpe);
      paperSum += paperEpe;
      EXPECT_LE(epe, c.bound) << image.name << ", " << c.name;
      sum += epe;
      ++count;
    }
  }
  std::printf("mean EPE %.3f over %d cases (paper preset: %.3f)\n", sum / count, count, paperSum / count);
  // The target is 0.25 px; measured 0.229 (OpenCV DIS medium: 0.11 on the same pairs).
  EXPECT_LE(sum / count, 0.25);
}

// The paper preset, measured and pinned as it is, not tuned: with k = 1e-4 on
// band-passed intensities the responses are nearly flat, so eq. 14 returns close to
// the centre of the search area and the flow stays near zero whatever the motion.
TEST(FlowAccuracy, PaperPresetIsNearlyFlatAsPublished) {
  const FlowParams params = preset("paper");
  const ImageF face = facsimile::testing::megamindFace(30);
  const WarpedPair pair = warpPair(face, Motion::translation(1.5, -0.7));
  const FlowField result = cpu::computeFlow(pair.frame1, pair.frame2, params);
  const FlowStats stats = flowStats(result.flow, kBorder);
  const double epe = meanEndpointError(result.flow, pair.truth, kBorder);
  std::printf("paper preset on a (1.5, -0.7) shift: mean (%.3f, %.3f), EPE %.3f px\n", stats.meanU, stats.meanV, epe);
  EXPECT_LT(std::abs(stats.meanU), 0.05);
  EXPECT_LT(std::abs(stats.meanV), 0.05);
  EXPECT_GT(epe, 1.5);  // |(1.5, -0.7)| = 1.66: no better than zero flow
}

// With a sharper k the paper's method does follow a shift (used by the parity tests
// as the "flow not near zero" case): it lands on the right side, short of the truth.
TEST(FlowAccuracy, PaperMethodWithSharperKMoves) {
  FlowParams params = preset("paper");
  applyOverrides(params, "k=0.05");
  const WarpedPair pair = warpPair(facsimile::testing::megamindFace(30), Motion::translation(2.0, 1.0));
  const FlowStats stats = flowStats(cpu::computeFlow(pair.frame1, pair.frame2, params).flow, kBorder);
  EXPECT_GT(stats.meanU, 0.1);  // measured 0.19 of 2.0
  EXPECT_GT(stats.meanV, 0.04);  // measured 0.08 of 1.0
}
