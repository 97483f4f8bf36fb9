// FrameTracker::finish(upcoming): the next frame's flows start before this frame's
// fits and are withdrawn where the fits change what they must be. A track that looks
// ahead must read exactly what a track that does not reads — every region, fit and
// AU of every frame, to the bit — through the events that withdraw: re-anchoring,
// the region of interest following the face, scene cuts, and a begin() given
// another frame than the one looked ahead to.
#include <gtest/gtest.h>

#include <cstdio>
#include <opencv2/core.hpp>
#include <vector>

#include "track/frame_tracker.h"
#include "flow/params.h"
#include "support/gpu_test.h"
#include "support/region_sequence.h"
#include "support/test_images.h"

namespace facsimile::track {
namespace {

using motion::RegionId;

// 50 steps that make every withdrawal happen: the head drifts right until the
// tracker re-anchors; the eyes close (a closed eye is never an anchor) and the head
// drifts back left past the region of interest's margin, which must then follow it;
// the eyes open and the tracker re-anchors; the brows rise and the mouth opens.
std::vector<testing::RegionStep> withdrawingScript() {
  std::vector<testing::RegionStep> script(50);
  for (int t = 0; t < 50; ++t) {
    testing::RegionStep& s = script[t];
    if (t >= 4 && t < 13) s.face.a[0] = 1.8;  // 16 px: over kReanchorDistance in the face frame (x0.84)
    if (t >= 21 && t < 33) s.face.a[0] = -1.8;
    const double lid = t >= 13 && t < 21 ? -0.08 : t >= 33 && t < 41 ? 0.08 : 0.0;  // to half open and back
    for (RegionId eye : {RegionId::EyeLeft, RegionId::EyeRight}) s.own[static_cast<int>(eye)].a[5] = lid;
    if (t >= 41 && t < 46)
      for (RegionId brow : {RegionId::BrowLeft, RegionId::BrowRight}) s.own[static_cast<int>(brow)].a[3] = -0.15;
    if (t >= 41 && t < 46) s.own[static_cast<int>(RegionId::Mouth)].a[5] = 0.012;
  }
  return script;
}

// Everything a frame's results say, compared to the bit.
void expectSameFrame(const FrameTracker& plain, const FrameTracker& ahead, int frame) {
  SCOPED_TRACE("frame " + std::to_string(frame));
  ASSERT_EQ(plain.tracked(), ahead.tracked());
  EXPECT_EQ(plain.state(), ahead.state());
  EXPECT_EQ(plain.intensities(), ahead.intensities());
  ASSERT_EQ(plain.regions() != nullptr, ahead.regions() != nullptr);
  if (plain.regions())
    for (RegionId id : motion::kRegions) {
      const auto &a = (*plain.regions())[id], &b = (*ahead.regions())[id];
      ASSERT_EQ(a.size(), b.size());
      for (size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].x, b[i].x);
        EXPECT_EQ(a[i].y, b[i].y);
      }
    }
  ASSERT_EQ(plain.velocities() != nullptr, ahead.velocities() != nullptr);
  if (plain.velocities())
    for (RegionId id : motion::kRegions) {
      const motion::FitResult &a = (*plain.velocities())[id], &b = (*ahead.velocities())[id];
      EXPECT_EQ(a.rmse, b.rmse);
      EXPECT_EQ(a.params.a, b.params.a);
      EXPECT_EQ(a.params.p0, b.params.p0);
      EXPECT_EQ(a.params.p1, b.params.p1);
      EXPECT_EQ(a.params.c, b.params.c);
    }
  ASSERT_EQ(plain.flow() != nullptr, ahead.flow() != nullptr);
}

class FrameTrackerLookAhead : public testing::GpuTest {};

TEST_F(FrameTrackerLookAhead, ReadsWhatATrackWithoutItReads) {
  testing::RegionSequence seq = testing::makeRegionSequence(testing::megamindFace(30), testing::megamindRegions(),
                                                            withdrawingScript(), 8.0);
  // A scene cut into the negative and back: two cuts, after which the given regions
  // track on from where they are.
  constexpr int kCut = 47;
  ImageF& negative = seq.frames[kCut];
  for (float& v : negative.data) v = 255.0f - v;

  FrameTrackerSettings settings;
  settings.regions = seq.truth[0];
  settings.flow = flow::preset("facsimile");
  settings.neutralFrames = 3;
  settings.lookAhead = FrameTrackerSettings::LookAhead::Always;  // on lavapipe too
  const int width = seq.frames[0].width, height = seq.frames[0].height;
  FrameTracker plain(settings, width, height), ahead(settings, width, height);
  const cv::Mat colour;  // given regions: the cascades never look at it
  // At this frame begin() gets a copy of the frame looked ahead to, not the frame
  // itself: the flows computed for the one given are withdrawn.
  constexpr int kSwapped = 24;
  const ImageF swapped = seq.frames[kSwapped];

  ahead.begin(colour, seq.frames[0]);
  for (size_t t = 0; t < seq.frames.size(); ++t) {
    plain.add(colour, seq.frames[t]);
    const bool last = t + 1 == seq.frames.size();
    ahead.finish(last ? nullptr : &seq.frames[t + 1]);
    expectSameFrame(plain, ahead, static_cast<int>(t) + 1);
    if (t == kCut || t == kCut + 1) {
      EXPECT_NE(ahead.state().find("scene cut"), std::string::npos) << ahead.state();
    }
    if (!last) ahead.begin(colour, t + 1 == kSwapped ? swapped : seq.frames[t + 1]);
  }
  std::printf("[lookahead] %zu frames: %d tracks, %d re-anchors; flows looked ahead and withdrawn: %d\n",
              seq.frames.size(), ahead.tracks(), ahead.reanchors(), ahead.withdrawn());
  EXPECT_EQ(plain.withdrawn(), 0);
  EXPECT_EQ(ahead.tracks(), 1);
  EXPECT_GE(ahead.reanchors(), 2);  // the drifts
  // Each re-anchoring, the region moved at least once, and the swapped frame. A
  // cut withdraws nothing: nothing is started across one.
  EXPECT_GE(ahead.withdrawn(), ahead.reanchors() + 1 + 1);
}

}  // namespace
}  // namespace facsimile::track
