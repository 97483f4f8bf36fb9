// Flow metrics on examples small enough to work out by hand.
#include "flow/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "core/error.h"

namespace facsimile::flow {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// A 3x3 field at rest except the centre, which moves by (3, 4): endpoint error 5.
ImageF centreMoves() {
  ImageF flow(3, 3, 2, 0.0f);
  flow.at(1, 1, 0) = 3;
  flow.at(1, 1, 1) = 4;
  return flow;
}

TEST(MetricsTest, CompareImagesOverAllChannels) {
  ImageF a(2, 1, 2), b(2, 1, 2);
  a.data = {1, 2, 3, 4};
  b.data = {1, 2.5f, 1, 4};  // |differences| 0, 0.5, 2, 0
  const Difference d = compareImages(a, b);
  EXPECT_DOUBLE_EQ(d.maxAbs, 2.0);
  EXPECT_DOUBLE_EQ(d.meanAbs, 0.625);
  // Symmetric.
  EXPECT_DOUBLE_EQ(compareImages(b, a).maxAbs, 2.0);
}

TEST(MetricsTest, CompareIdenticalImagesIsZeroEvenWithInfinities) {
  ImageF a(3, 2, 1);
  a.data = {0, -1, kInf, -kInf, 1e30f, -0.0f};
  ImageF b = a;
  b.data[5] = 0.0f;  // -0 and +0 are the same value
  const Difference d = compareImages(a, b);
  EXPECT_EQ(d.maxAbs, 0.0);
  EXPECT_EQ(d.meanAbs, 0.0);
}

TEST(MetricsTest, NanCountsAsInfiniteDifference) {
  ImageF a(2, 2, 1, 1.0f), b(2, 2, 1, 1.0f);
  b.data[3] = kNan;
  EXPECT_EQ(compareImages(a, b).maxAbs, std::numeric_limits<double>::infinity());
  EXPECT_EQ(compareImages(b, a).meanAbs, std::numeric_limits<double>::infinity());
  // NaN against NaN is still a failure, not a match.
  EXPECT_EQ(compareImages(b, b).maxAbs, std::numeric_limits<double>::infinity());
  // Opposite infinities differ infinitely.
  a.data[0] = kInf;
  b.data[0] = -kInf;
  b.data[3] = 1.0f;
  EXPECT_EQ(compareImages(a, b).maxAbs, std::numeric_limits<double>::infinity());
}

TEST(MetricsTest, CompareRejectsDifferentShapes) {
  EXPECT_THROW(compareImages(ImageF(2, 3, 1), ImageF(3, 2, 1)), Error);
  EXPECT_THROW(compareImages(ImageF(2, 2, 1), ImageF(2, 2, 2)), Error);
}

TEST(MetricsTest, EndpointErrorByHand) {
  const ImageF truth(3, 3, 2, 0.0f);
  EXPECT_DOUBLE_EQ(meanEndpointError(centreMoves(), truth), 5.0 / 9.0);
  // The border keeps only the centre.
  EXPECT_DOUBLE_EQ(meanEndpointError(centreMoves(), truth, 1), 5.0);
  // Only the difference matters, and it is symmetric.
  ImageF shifted = centreMoves();
  ImageF shiftedTruth = truth;
  for (size_t p = 0; p < shifted.pixels(); ++p) {
    shifted.data[2 * p] += 10;
    shiftedTruth.data[2 * p] += 10;
  }
  EXPECT_DOUBLE_EQ(meanEndpointError(shiftedTruth, shifted), 5.0 / 9.0);
}

TEST(MetricsTest, EndpointErrorBorderExcludesEdges) {
  // 6x4: edges wrong by (0, 2), interior (a 4x2 window at border 1) exact but for one
  // pixel wrong by (1, 0).
  const ImageF truth(6, 4, 2, 0.0f);
  ImageF flow(6, 4, 2, 0.0f);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 6; ++x)
      if (x == 0 || y == 0 || x == 5 || y == 3) flow.at(x, y, 1) = 2;
  flow.at(2, 1, 0) = 1;
  EXPECT_DOUBLE_EQ(meanEndpointError(flow, truth, 1), 1.0 / 8.0);
  EXPECT_DOUBLE_EQ(meanEndpointError(flow, truth, 0), (16 * 2.0 + 1.0) / 24.0);
}

TEST(MetricsTest, EndpointErrorRejectsBadInput) {
  const ImageF truth(3, 3, 2);
  EXPECT_THROW(meanEndpointError(centreMoves(), ImageF(3, 4, 2)), InputError);
  EXPECT_THROW(meanEndpointError(ImageF(3, 3, 1), ImageF(3, 3, 1)), InputError);
  EXPECT_THROW(meanEndpointError(centreMoves(), truth, 2), InputError);  // 3x3 has no pixel 2 from every edge
  EXPECT_THROW(meanEndpointError(centreMoves(), truth, -1), InputError);
  EXPECT_THROW(meanEndpointError(ImageF(0, 0, 2), ImageF(0, 0, 2)), InputError);
  // A wide but short field: the border is checked per axis.
  EXPECT_THROW(meanEndpointError(ImageF(10, 2, 2), ImageF(10, 2, 2), 1), InputError);
  EXPECT_NO_THROW(meanEndpointError(ImageF(10, 3, 2), ImageF(10, 3, 2), 1));
}

TEST(MetricsTest, EndpointErrorMatchesDirectSumOnRandomField) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<float> value(-8.0f, 8.0f);
  ImageF flow(17, 11, 2), truth(17, 11, 2);
  for (float& v : flow.data) v = value(rng);
  for (float& v : truth.data) v = value(rng);
  double sum = 0;
  int count = 0;
  for (int y = 2; y < 9; ++y)
    for (int x = 2; x < 15; ++x, ++count)
      sum += std::sqrt(std::pow(double{flow.at(x, y, 0)} - truth.at(x, y, 0), 2) +
                       std::pow(double{flow.at(x, y, 1)} - truth.at(x, y, 1), 2));
  EXPECT_NEAR(meanEndpointError(flow, truth, 2), sum / count, 1e-12);
}

// Regression: Middlebury ground truth marks unknown flow with |u| or |v| above 1e9, and
// those pixels were averaged in, so one occluded pixel made the EPE about 1e9 / N.
TEST(MetricsTest, EndpointErrorSkipsUnknownTruth) {
  ImageF truth(3, 3, 2, 0.0f);
  truth.at(1, 1, 0) = 1e10f;  // the centre, where centreMoves() is wrong by 5
  EXPECT_DOUBLE_EQ(meanEndpointError(centreMoves(), truth), 0.0);
  // Unknown in either component, either sign, or infinite: 8 known pixels remain.
  ImageF flow(3, 3, 2, 0.0f);
  flow.at(0, 0, 0) = 4;  // known and wrong by 4
  const float markers[][2] = {{0, -2e9f}, {-1e30f, 0}, {kInf, 0}, {0, -kInf}};
  for (const auto& marker : markers) {
    truth.at(1, 1, 0) = marker[0];
    truth.at(1, 1, 1) = marker[1];
    EXPECT_DOUBLE_EQ(meanEndpointError(flow, truth), 4.0 / 8.0) << marker[0] << ", " << marker[1];
  }
  // The threshold itself is known flow (the reference tests |u| > 1e9).
  truth.at(1, 1, 0) = 1e9f;
  truth.at(1, 1, 1) = 0;
  flow.at(1, 1, 0) = 1e9f;
  EXPECT_DOUBLE_EQ(meanEndpointError(flow, truth), 4.0 / 9.0);
  // Only the truth marks pixels unknown: a huge estimate is an error, not a marker.
  EXPECT_GT(meanEndpointError(truth, ImageF(3, 3, 2, 0.0f)), 1e8);
}

TEST(MetricsTest, EndpointErrorCountsKnownPixelsInsideTheBorder) {
  // 4x3 at border 1 keeps (1, 1) and (2, 1); (2, 1) is unknown, (1, 1) wrong by 2.
  ImageF truth(4, 3, 2, 0.0f), flow(4, 3, 2, 0.0f);
  truth.at(2, 1, 1) = 5e9f;
  flow.at(1, 1, 0) = 2;
  flow.at(2, 1, 0) = 100;  // ignored: the truth there is unknown
  flow.at(0, 0, 0) = 7;    // ignored: in the border
  EXPECT_DOUBLE_EQ(meanEndpointError(flow, truth, 1), 2.0);
  EXPECT_DOUBLE_EQ(meanEndpointError(flow, truth, 0), (2.0 + 7.0) / 11.0);
}

TEST(MetricsTest, EndpointErrorWithNoKnownTruthIsRefused) {
  ImageF truth(3, 3, 2, 2e9f);
  EXPECT_THROW(meanEndpointError(centreMoves(), truth), InputError);
  // Known pixels only in the border are none either.
  truth.at(0, 0, 0) = truth.at(0, 0, 1) = 0;
  EXPECT_NO_THROW(meanEndpointError(centreMoves(), truth));
  EXPECT_THROW(meanEndpointError(centreMoves(), truth, 1), InputError);
}

// NaN is no marker: a NaN in either field poisons the mean, so it cannot pass a bound.
TEST(MetricsTest, EndpointErrorIsNanIfEitherFieldHasNan) {
  ImageF truth(3, 3, 2, 0.0f);
  truth.at(2, 2, 1) = kNan;
  EXPECT_TRUE(std::isnan(meanEndpointError(centreMoves(), truth)));
  EXPECT_TRUE(std::isnan(meanEndpointError(truth, ImageF(3, 3, 2, 0.0f))));
}

TEST(MetricsTest, FlowStatsByHand) {
  ImageF flow(2, 1, 2);
  flow.data = {3, 4, -1, 0};
  const FlowStats stats = flowStats(flow);
  EXPECT_DOUBLE_EQ(stats.meanU, 1.0);
  EXPECT_DOUBLE_EQ(stats.meanV, 2.0);
  EXPECT_DOUBLE_EQ(stats.meanMagnitude, 3.0);  // (5 + 1) / 2

  const FlowStats centre = flowStats(centreMoves(), 1);
  EXPECT_DOUBLE_EQ(centre.meanU, 3.0);
  EXPECT_DOUBLE_EQ(centre.meanV, 4.0);
  EXPECT_DOUBLE_EQ(centre.meanMagnitude, 5.0);
  EXPECT_DOUBLE_EQ(flowStats(centreMoves()).meanMagnitude, 5.0 / 9.0);
}

TEST(MetricsTest, FlowStatsSkipsUnknownFlow) {
  ImageF flow(4, 1, 2);
  flow.data = {3, 4, 2e9f, 0, -1, 0, 0, -kInf};  // (3,4), unknown, (-1,0), unknown
  const FlowStats stats = flowStats(flow);
  EXPECT_DOUBLE_EQ(stats.meanU, 1.0);
  EXPECT_DOUBLE_EQ(stats.meanV, 2.0);
  EXPECT_DOUBLE_EQ(stats.meanMagnitude, 3.0);
  EXPECT_THROW(flowStats(ImageF(2, 2, 2, -3e9f)), InputError);
}

TEST(MetricsTest, FlowStatsRejectsBadInput) {
  EXPECT_THROW(flowStats(ImageF(3, 3, 3)), InputError);
  EXPECT_THROW(flowStats(centreMoves(), 2), InputError);
  EXPECT_THROW(flowStats(centreMoves(), -1), InputError);
}

TEST(MetricsTest, UnknownFlowMarker) {
  EXPECT_TRUE(isKnownFlow(0, 0));
  EXPECT_TRUE(isKnownFlow(1e9f, -1e9f));
  EXPECT_FALSE(isKnownFlow(1.0001e9f, 0));
  EXPECT_FALSE(isKnownFlow(0, -1.0001e9f));
  EXPECT_FALSE(isKnownFlow(kInf, 0));
  EXPECT_TRUE(isKnownFlow(kNan, 0));  // not a marker; see EndpointErrorIsNanIfEitherFieldHasNan
}

}  // namespace
}  // namespace facsimile::flow
