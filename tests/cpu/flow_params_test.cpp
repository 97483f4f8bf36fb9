// Presets and --set overrides: the paper preset is pinned to the paper's values,
// overrides reach every field, and bad names or values are refused with a message.
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/image.h"
#include "flow/params.h"

using namespace facsimile;
using namespace facsimile::flow;

TEST(FlowParams, PaperPresetIsExactlyThePaper) {
  const FlowParams p = preset("paper");
  EXPECT_EQ(p.n, 1);
  EXPECT_EQ(p.N, 4);
  EXPECT_EQ(p.response, Response::Fixed);
  EXPECT_FLOAT_EQ(p.k, 1e-4f);
  EXPECT_FLOAT_EQ(p.sigma, 1.0f);
  EXPECT_EQ(p.radius, 3);
  EXPECT_EQ(p.iterations, 3);
  EXPECT_FLOAT_EQ(p.eps, 1e-3f);
  EXPECT_TRUE(p.maskCentre);
  EXPECT_EQ(p.levels, 1);
  EXPECT_EQ(p.warps, 1);
  // Table 1's weights 1 2 1 / 2 4 2 / 1 2 1 sum to 16.
  EXPECT_EQ(propagationScale(p), 1.0f / 16.0f);
}

TEST(FlowParams, OverridesReachEveryField) {
  FlowParams p = preset("paper");
  EXPECT_EQ(iterationsAt(p, 0, true), p.iterations);  // -1: a chained flow takes `iterations`
  applyOverrides(p, "n=2,N=5,k=0.05,kappa=3,noise=0.5,sigma=1.5,radius=5,iterations=7,coarse_iterations=9,"
                    "chained_search=1,chained_iterations=4,eps=0.01,response=relative,centre=0,levels=2,warps=3");
  EXPECT_EQ(p.n, 2);
  EXPECT_EQ(p.N, 5);
  EXPECT_FLOAT_EQ(p.k, 0.05f);
  EXPECT_FLOAT_EQ(p.kappa, 3.0f);
  EXPECT_FLOAT_EQ(p.noise, 0.5f);
  EXPECT_FLOAT_EQ(p.sigma, 1.5f);
  EXPECT_EQ(p.radius, 5);
  EXPECT_EQ(p.iterations, 7);
  EXPECT_EQ(p.coarseIterations, 9);
  EXPECT_EQ(iterationsAt(p, 0), 7);
  EXPECT_EQ(iterationsAt(p, 1), 9);
  EXPECT_EQ(p.chainedSearch, 1);
  EXPECT_EQ(p.chainedIterations, 4);
  EXPECT_EQ(iterationsAt(p, 0, true), 4);
  // What a chained flow's stages get, and a level of a flow through the pyramid.
  EXPECT_EQ(levelParams(p, 0, true).N, 1);
  EXPECT_EQ(levelParams(p, 0, true).iterations, 4);
  EXPECT_EQ(levelParams(p, 1).N, 5);
  EXPECT_EQ(levelParams(p, 1).iterations, 9);
  EXPECT_FLOAT_EQ(p.eps, 0.01f);
  EXPECT_EQ(p.response, Response::Relative);
  EXPECT_FALSE(p.maskCentre);
  EXPECT_EQ(p.levels, 2);
  EXPECT_EQ(p.warps, 3);
  EXPECT_EQ(propagationScale(p), 1.0f / 12.0f);  // without the centre's 4, the weights sum to 12
}

TEST(FlowParams, BadOverridesAreRefusedByName) {
  auto refuses = [](const char* text, const char* mention) {
    FlowParams p = preset("facsimile");
    try {
      applyOverrides(p, text);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(mention), std::string::npos) << e.what();
    }
  };
  refuses("bogus=1", "bogus");
  refuses("n=-1", "n");
  refuses("N=0", "N");
  refuses("k=abc", "k=abc");
  refuses("k=0", "k");
  refuses("sigma=nan", "sigma");
  refuses("iterations=1000", "iterations");
  refuses("chained_iterations=-2", "chained_iterations");
  refuses("chained_search=0", "chained_search");
  refuses("response=magic", "magic");
  refuses("levels=9", "levels");
  refuses("n", "name=value");
  refuses("n=1,,N=2", "empty");
}

TEST(FlowParams, UnknownPresetIsRefused) { EXPECT_THROW(preset("fast"), InputError); }

TEST(FlowParams, GaussianWeightsAreNormalised) {
  FlowParams p = preset("paper");
  const auto w = gaussianWeights(p);
  ASSERT_EQ(w.size(), 4u);
  double sum = w[0];
  for (size_t i = 1; i < w.size(); ++i) sum += 2.0 * w[i];
  EXPECT_NEAR(sum, 1.0, 1e-6);
  EXPECT_GT(w[0], w[1]);
}

TEST(FlowParams, MinimumFrameSideCoversWindowAndLevels) {
  FlowParams p = preset("paper");
  EXPECT_EQ(minimumFrameSide(p), 11);  // 2(n+N)+1 at one level
  p.levels = 3;
  EXPECT_EQ(minimumFrameSide(p), 44);
}

// Regression: frames too large for the shaders' 32-bit indexing and dispatch limits
// (a 16×270000 image used to reach vkCmdDispatch with 67500 groups) are refused first.
TEST(FlowParams, FramesTooLargeAreRefused) {
  const FlowParams p = preset("paper");
  const ImageF wide(kMaxFrameSide + 1, 16), tall(16, kMaxFrameSide + 1);
  EXPECT_THROW(checkFramePair(wide, wide, p), InputError);
  EXPECT_THROW(checkFramePair(tall, tall, p), InputError);
  const ImageF largest(kMaxFrameSide, 16);
  EXPECT_NO_THROW(checkFramePair(largest, largest, p));
}

TEST(FlowParams, FramesMustMatchAndBeGrey) {
  const FlowParams p = preset("paper");
  const ImageF a(40, 30), b(41, 30), colour(40, 30, 3);
  EXPECT_THROW(checkFramePair(a, b, p), InputError);
  EXPECT_THROW(checkFramePair(colour, colour, p), InputError);
  const ImageF small(10, 30);
  EXPECT_THROW(checkFramePair(small, small, p), InputError);
  EXPECT_NO_THROW(checkFramePair(a, a, p));
}
