// The closed loop's truth and its scoring (engine/synth): the scripted timelines'
// shapes (neutral lead-in, peaks, lengths, stretching with --frames) and the metrics
// (Pearson, MAE, leakage with coupled AUs left out).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "synth/au_timeline.h"
#include "synth/loop_metrics.h"

namespace facsimile::synth {
namespace {

float peakOf(const std::vector<float>& curve) {
  float p = 0.0f;
  for (float v : curve) p = std::max(p, v);
  return p;
}

int risingEdges(const std::vector<float>& curve, float level) {
  int edges = 0;
  for (size_t i = 1; i < curve.size(); ++i) edges += curve[i - 1] < level && curve[i] >= level;
  return edges;
}

TEST(SynthTimeline, PaperLengthsAndDrivenAus) {
  EXPECT_EQ(defaultFrames(Sequence::Surprise), 60);
  EXPECT_EQ(defaultFrames(Sequence::Smile), 30);
  EXPECT_EQ(defaultFrames(Sequence::Blink), 42);
  EXPECT_EQ(scriptedTimeline(Sequence::Surprise).driven(), (std::vector<std::string>{"AU01", "AU02", "AU05", "AU26"}));
  EXPECT_EQ(scriptedTimeline(Sequence::Smile).driven(), (std::vector<std::string>{"AU06", "AU12"}));
  EXPECT_EQ(scriptedTimeline(Sequence::Blink).driven(), (std::vector<std::string>{"AU45"}));
}

TEST(SynthTimeline, ShapesStartAndEndNeutral) {
  for (const std::string& name : sequenceNames()) {
    SCOPED_TRACE(name);
    const AuTimeline t = scriptedTimeline(parseSequence(name));
    EXPECT_EQ(t.frames, defaultFrames(t.sequence));
    EXPECT_GE(t.neutralLeadIn(), 6) << "the tracker learns its baselines from the lead-in";
    EXPECT_TRUE(t.at(t.frames - 1).empty()) << "back to neutral at the end";
    for (const auto& [au, curve] : t.curves) {
      ASSERT_EQ(curve.size(), static_cast<size_t>(t.frames));
      for (float v : curve) EXPECT_TRUE(v >= 0.0f && v <= 1.0f) << au;
      EXPECT_GE(peakOf(curve), 0.6f) << au;
      // Smooth: no frame-to-frame jump of more than half the range (a blink closes
      // in three frames: 0, 0.25, 0.75, 1).
      for (size_t i = 1; i < curve.size(); ++i) EXPECT_LE(std::abs(curve[i] - curve[i - 1]), 0.51f) << au << " at " << i;
    }
  }
  EXPECT_FLOAT_EQ(peakOf(scriptedTimeline(Sequence::Surprise).curves.at("AU01")), 1.0f);
  EXPECT_FLOAT_EQ(peakOf(scriptedTimeline(Sequence::Smile).curves.at("AU12")), 1.0f);
}

TEST(SynthTimeline, BlinksCloseAndOpenWithinEightFrames) {
  const AuTimeline t = scriptedTimeline(Sequence::Blink);
  const auto& curve = t.curves.at("AU45");
  EXPECT_EQ(risingEdges(curve, 0.5f), 3);
  // Each blink: from open (0) through closed (1) back to open within 8 frames.
  int start = -1;
  for (int i = 0; i < t.frames; ++i) {
    if (curve[i] > 0.0f && start < 0) start = i;
    if (curve[i] == 0.0f && start >= 0) {
      EXPECT_LE(i - start, 8) << "blink from frame " << start;
      start = -1;
    }
  }
}

TEST(SynthTimeline, StretchesWithTheLengthAsked) {
  const AuTimeline shorter = scriptedTimeline(Sequence::Surprise, 30);
  EXPECT_EQ(shorter.frames, 30);
  EXPECT_GT(peakOf(shorter.curves.at("AU02")), 0.99f);
  EXPECT_EQ(risingEdges(scriptedTimeline(Sequence::Blink, 84).curves.at("AU45"), 0.5f), 3);
  EXPECT_THROW(scriptedTimeline(Sequence::Smile, 1), InputError);
  EXPECT_THROW(parseSequence("anger"), InputError);
}

TEST(SynthMetrics, PearsonAndMeanAbsError) {
  const std::vector<double> a = {0, 1, 2, 3, 4}, b = {1, 3, 5, 7, 9}, c = {4, 3, 2, 1, 0};
  EXPECT_NEAR(pearson(a, b), 1.0, 1e-12);
  EXPECT_NEAR(pearson(a, c), -1.0, 1e-12);
  EXPECT_TRUE(std::isnan(pearson(a, {2, 2, 2, 2, 2})));
  EXPECT_NEAR(meanAbsError(a, c), (4 + 2 + 0 + 2 + 4) / 5.0, 1e-12);
}

TEST(SynthMetrics, LeakageLeavesCoupledAusOut) {
  AuCurves truth = {{"AU26", {0, 2, 4, 2, 0}}, {"AU06", {0, 1, 2, 1, 0}}};
  AuCurves read = {{"AU26", {0, 1, 2, 1, 0}}, {"AU25", {0, 5, 5, 5, 0}}, {"AU04", {0, 0, 0.7, 0, 0}}};
  const SequenceScore s = scoreSequence(truth, read);
  ASSERT_EQ(s.driven.size(), 2u);
  EXPECT_EQ(s.driven[0].au, "AU06");
  EXPECT_FALSE(s.driven[0].read);
  EXPECT_FALSE(s.driven[0].met()) << "an AU the tracker cannot read misses its target";
  EXPECT_FALSE(s.correlationMet());
  EXPECT_TRUE(s.driven[1].read);
  EXPECT_NEAR(s.driven[1].correlation, 1.0, 1e-9);
  EXPECT_EQ(s.leakAu, "AU04");
  EXPECT_NEAR(s.leak, 0.7, 1e-12);
  EXPECT_EQ(s.coupledAu, "AU25");
  EXPECT_TRUE(s.leakageMet());
  // Frames without a face are left out.
  const SequenceScore masked = scoreSequence(truth, read, {true, true, false, true, true});
  EXPECT_EQ(masked.frames, 4);
  EXPECT_NEAR(masked.leak, 0.0, 1e-12);
}

// An empty cell (NaN) is a frame the tracker did not read: a column of them is an
// AU not read; within a column the frames read are scored, and NaN leaks nothing.
TEST(SynthMetrics, EmptyCellsAreNotRead) {
  const double nan = std::nan("");
  AuCurves truth = {{"AU12", {0, 2, 4, 2, 0}}, {"AU09", {0, 1, 2, 1, 0}}};
  AuCurves read = {{"AU12", {0, 1, nan, 1, 0}}, {"AU09", {nan, nan, nan, nan, nan}}, {"AU17", {nan, 0.2, nan, 0, 0}}};
  const SequenceScore s = scoreSequence(truth, read);
  ASSERT_EQ(s.driven.size(), 2u);
  EXPECT_EQ(s.driven[0].au, "AU09");
  EXPECT_FALSE(s.driven[0].read);
  EXPECT_TRUE(s.driven[1].read);
  EXPECT_NEAR(s.driven[1].correlation, 1.0, 1e-9);
  EXPECT_NEAR(s.driven[1].recoveredPeak, 1.0, 1e-12);
  EXPECT_EQ(s.leakAu, "AU17");
  EXPECT_NEAR(s.leak, 0.2, 1e-12);
}

// The AU sequences: each AU alone rises to 1 and back over 50 frames; AU43 holds
// beyond a blink; combinations drive each of theirs; a bad name says what is allowed.
TEST(SynthTimeline, AuSequences) {
  const AuTimeline one = scriptedTimeline(parseSequence("AU06"));
  EXPECT_EQ(one.frames, 50);
  EXPECT_EQ(one.driven(), (std::vector<std::string>{"AU06"}));
  EXPECT_FLOAT_EQ(peakOf(one.curves.at("AU06")), 1.0f);
  EXPECT_EQ(one.neutralLeadIn(), 9);
  EXPECT_EQ(one.curves.at("AU06").back(), 0.0f);
  const AuTimeline both = scriptedTimeline(parseSequence("AU17+AU24"));
  EXPECT_EQ(both.driven(), (std::vector<std::string>{"AU17", "AU24"}));
  const AuTimeline closed = scriptedTimeline(parseSequence("AU43"));
  EXPECT_EQ(closed.frames, 64);
  int shut = 0;
  for (float v : closed.curves.at("AU43")) shut += v >= 1.0f;
  EXPECT_GE(shut, 40) << "AU43 holds longer than a blink's half second";
  EXPECT_EQ(risingEdges(scriptedTimeline(parseSequence("AU45")).curves.at("AU45"), 0.5f), 3);
  for (const std::string& name : allAuSequenceNames()) EXPECT_NO_THROW(parseSequence(name)) << name;
  EXPECT_THROW(parseSequence("AU99"), InputError);
  EXPECT_THROW(parseSequence("AU06+AU06"), InputError);
  EXPECT_THROW(parseSequence("AU06+"), InputError);
  try {
    parseSequence("AU6");
    FAIL() << "AU6 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'AU6' is not an AU of the 3D face"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace facsimile::synth
