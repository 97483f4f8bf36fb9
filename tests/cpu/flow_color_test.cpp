// The Middlebury colour coding: white at rest, the wheel's hues in the documented
// directions, saturation by magnitude, and black for pixels that carry no flow.
#include "flow/flow_color.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "core/error.h"

namespace facsimile::flow {
namespace {

struct Bgr {
  float b, g, r;
};

Bgr colourOf(const ImageF& image, int x, int y = 0) {
  return {image.at(x, y, 0), image.at(x, y, 1), image.at(x, y, 2)};
}

// One pixel (u, v) drawn at the given scale.
Bgr colourOf(float u, float v, float maxMagnitude) {
  ImageF flow(1, 1, 2);
  flow.data = {u, v};
  return colourOf(flowToColor(flow, maxMagnitude), 0);
}

void expectBgr(const Bgr& c, float b, float g, float r, float tolerance = 1e-3f) {
  EXPECT_NEAR(c.b, b, tolerance);
  EXPECT_NEAR(c.g, g, tolerance);
  EXPECT_NEAR(c.r, r, tolerance);
}

TEST(FlowColorTest, ZeroFlowIsWhite) {
  const ImageF image = flowToColor(ImageF(5, 3, 2, 0.0f));
  ASSERT_EQ(image.width, 5);
  ASSERT_EQ(image.height, 3);
  ASSERT_EQ(image.channels, 3);
  for (float value : image.data) EXPECT_EQ(value, 255.0f);
}

// Expected values are the wheel's entries worked by hand from its definition
// (atan2(-v, -u) / pi mapped onto 55 hues, entries floor(255 * i / ramp length)).
TEST(FlowColorTest, AxisDirectionsAtFullScaleHaveTheWheelsHues) {
  // +u: the wheel's first entry, pure red.
  expectBgr(colourOf(1, 0, 1), 0, 0, 255);
  // -u: entry 27, third of the cyan->blue ramp (g = 255 - floor(510 / 11)).
  expectBgr(colourOf(-1, 0, 1), 255, 209, 0);
  // +v: halfway between entries 13 and 14 of the red->yellow ramp: orange-yellow.
  expectBgr(colourOf(0, 1, 1), 0, (221 + 238) / 2.0f, 255);
  // -v: halfway between entries 40 and 41 of the blue->magenta ramp: violet-blue.
  expectBgr(colourOf(0, -1, 1), 255, 0, (78 + 98) / 2.0f);
}

TEST(FlowColorTest, LeftIsCyanRightIsRed) {
  const Bgr right = colourOf(1, 0, 1);
  EXPECT_EQ(right.r, 255.0f);
  EXPECT_LT(right.g, 20.0f);
  EXPECT_LT(right.b, 20.0f);
  const Bgr left = colourOf(-1, 0, 1);
  EXPECT_LT(left.r, 20.0f);
  EXPECT_GT(left.g, 150.0f);
  EXPECT_GT(left.b, 150.0f);
}

// Directions just either side of +u (where atan2 jumps from -pi to +pi) land on the
// wheel's first and last entries: both red, differing by one step of the magenta->red
// ramp (b = 255 - floor(255 * 5 / 6) = 43), as in the reference.
TEST(FlowColorTest, HueAcrossTheSeamDiffersByOneWheelStep) {
  const Bgr above = colourOf(1, 1e-4f, 2);
  const Bgr below = colourOf(1, -1e-4f, 2);
  expectBgr(above, 127.5f, 127.5f, 255, 0.1f);
  expectBgr(below, (43 + 255) / 2.0f, 127.5f, 255, 0.1f);
}

TEST(FlowColorTest, SaturationFollowsMagnitude) {
  // Half the scale: halfway from white to red.
  expectBgr(colourOf(0.5f, 0, 1), 127.5f, 127.5f, 255);
  // The scale is a divisor: the same direction at magnitude 3 of 6.
  expectBgr(colourOf(3, 0, 6), 127.5f, 127.5f, 255);
  // Beyond the scale: full hue, darkened to 75%, not clipped to the in-range colour.
  expectBgr(colourOf(2, 0, 1), 0, 0, 0.75f * 255);
  expectBgr(colourOf(-5, 0, 1), 0.75f * 255, 0.75f * 209, 0);
}

TEST(FlowColorTest, AutomaticScaleIsTheLargestFiniteMagnitude) {
  ImageF flow(4, 1, 2);
  const float inf = std::numeric_limits<float>::infinity();
  flow.data = {3, 4, 1.5f, 2, inf, 0, 0, 0};  // magnitudes 5, 2.5, inf, 0
  const ImageF image = flowToColor(flow);
  // (3,4) is at the scale: fully saturated, so one channel is 255 and one is 0.
  const Bgr full = colourOf(image, 0);
  EXPECT_EQ(std::max({full.b, full.g, full.r}), 255.0f);
  EXPECT_NEAR(std::min({full.b, full.g, full.r}), 0.0f, 1e-3f);
  // (1.5,2), same direction at half the scale: halfway to white.
  const Bgr half = colourOf(image, 1);
  EXPECT_NEAR(half.b, (full.b + 255) / 2, 1e-3f);
  EXPECT_NEAR(half.g, (full.g + 255) / 2, 1e-3f);
  EXPECT_NEAR(half.r, (full.r + 255) / 2, 1e-3f);
  expectBgr(colourOf(image, 2), 0, 0, 0);
  expectBgr(colourOf(image, 3), 255, 255, 255);
}

TEST(FlowColorTest, NonFinitePixelsAreBlack) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  ImageF flow(4, 1, 2);
  flow.data = {nan, 0, 0, nan, -inf, 1, 1, 1};
  const ImageF image = flowToColor(flow);
  for (int x = 0; x < 3; ++x) expectBgr(colourOf(image, x), 0, 0, 0);
  // The finite neighbour is unaffected: it alone sets the scale, so it is saturated.
  EXPECT_EQ(std::max({colourOf(image, 3).b, colourOf(image, 3).g, colourOf(image, 3).r}), 255.0f);
}

// Regression: Middlebury's unknown-flow marker (|u| or |v| above 1e9) was drawn as
// flow and, with the automatic scale, turned every real pixel white.
TEST(FlowColorTest, UnknownFlowIsBlackAndSetsNoScale) {
  ImageF flow(5, 1, 2);
  flow.data = {3, 4, 1e10f, 0, 0, -2e9f, 1.5f, 2, -1e30f, 1e30f};
  for (float maxMagnitude : {0.0f, 5.0f}) {
    const ImageF image = flowToColor(flow, maxMagnitude);
    for (int x : {1, 2, 4}) expectBgr(colourOf(image, x), 0, 0, 0);
    // (3,4) is the largest known magnitude: fully saturated; (1.5,2) halfway to white.
    const Bgr full = colourOf(image, 0);
    EXPECT_EQ(std::max({full.b, full.g, full.r}), 255.0f) << maxMagnitude;
    EXPECT_NEAR(std::min({full.b, full.g, full.r}), 0.0f, 1e-3f) << maxMagnitude;
    const Bgr half = colourOf(image, 3);
    EXPECT_NEAR(half.r, (full.r + 255) / 2, 1e-3f) << maxMagnitude;
    EXPECT_NEAR(half.g, (full.g + 255) / 2, 1e-3f) << maxMagnitude;
    EXPECT_NEAR(half.b, (full.b + 255) / 2, 1e-3f) << maxMagnitude;
  }
  // The threshold itself is known flow, drawn beyond a small scale (darkened red).
  expectBgr(colourOf(1e9f, 0, 1), 0, 0, 0.75f * 255);
  // All unknown: all black, and no division by a zero scale.
  for (float value : flowToColor(ImageF(3, 2, 2, 5e9f)).data) EXPECT_EQ(value, 0.0f);
}

TEST(FlowColorTest, AllValuesStayInByteRange) {
  ImageF flow(32, 32, 2);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      flow.at(x, y, 0) = static_cast<float>(x - 16);
      flow.at(x, y, 1) = static_cast<float>(y - 16);
    }
  for (float maxMagnitude : {0.0f, 4.0f}) {
    for (float value : flowToColor(flow, maxMagnitude).data) {
      EXPECT_GE(value, 0.0f);
      EXPECT_LE(value, 255.0f);
    }
  }
}

TEST(FlowColorTest, RejectsBadArguments) {
  EXPECT_THROW(flowToColor(ImageF(2, 2, 3)), InputError);
  EXPECT_THROW(flowToColor(ImageF(2, 2, 2), -1.0f), InputError);
  EXPECT_THROW(flowToColor(ImageF(2, 2, 2), std::numeric_limits<float>::quiet_NaN()), InputError);
}

}  // namespace
}  // namespace facsimile::flow
