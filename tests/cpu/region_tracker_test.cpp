// Region tracking from exact flow: a real face image moved by a known head motion
// and known eye, brow and mouth motions over 60 frames. Every fit must return the
// scripted parameters and every region must land on its true position. Also: the
// regions file's errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "core/error.h"
#include "motion/anchor_match.h"
#include "motion/region_tracker.h"
#include "motion/regions_json.h"
#include "support/region_sequence.h"
#include "support/test_images.h"

using namespace facsimile;
using namespace facsimile::motion;

namespace {

double worstCornerError(const FaceRegions& a, const FaceRegions& b) {
  double worst = 0.0;
  for (RegionId id : kRegions)
    for (size_t i = 0; i < a[id].size(); ++i)
      worst = std::max({worst, std::abs(a[id][i].x - b[id][i].x), std::abs(a[id][i].y - b[id][i].y)});
  return worst;
}

}  // namespace

TEST(RegionTracker, RecoversEveryScriptedParameterFromExactFlow) {
  const ImageF face = facsimile::testing::megamindFace(30);
  const auto script = facsimile::testing::expressionScript(60);
  const auto seq = facsimile::testing::makeRegionSequence(face, facsimile::testing::megamindRegions(), script);
  RegionTracker tracker(seq.truth[0], face.width, face.height);
  double worstParameter = 0.0, worstCorner = 0.0;
  for (size_t t = 0; t < script.size(); ++t) {
    tracker.step(seq.flows[t], nullptr);
    for (RegionId id : kRegions) {
      const FitResult& fit = tracker.fit(id);
      ASSERT_TRUE(fit.ok) << regionName(id) << " frame " << t;
      const MotionParams& want = id == RegionId::Face ? script[t].face : script[t].own[static_cast<int>(id)];
      double g[kMaxParameters], w[kMaxParameters];
      toVector(modelFor(id), fit.params, g);
      toVector(modelFor(id), want, w);
      for (int k = 0; k < parameterCount(modelFor(id)); ++k) worstParameter = std::max(worstParameter, std::abs(g[k] - w[k]));
    }
    worstCorner = std::max(worstCorner, worstCornerError(tracker.regions(), seq.truth[t + 1]));
  }
  std::printf("exact flow, 60 frames: worst parameter error %.2e, worst corner error %.2e px\n", worstParameter,
              worstCorner);
  EXPECT_LE(worstParameter, 1e-6);
  EXPECT_LE(worstCorner, 1e-3);
}

// Anchored to the first frame, the regions are placed by models fitted to the
// accumulated motion, which the per-frame models only approximate (a planar motion
// of planar motions is not planar, and pixels near a feature's edge change hands as
// it moves): close, not exact.
TEST(RegionTracker, AnchoredTrackingFollowsExactFlow) {
  const ImageF face = facsimile::testing::megamindFace(30);
  const auto script = facsimile::testing::expressionScript(60);
  const auto seq = facsimile::testing::makeRegionSequence(face, facsimile::testing::megamindRegions(), script);
  RegionTracker tracker(seq.truth[0], face.width, face.height);
  double worstCorner = 0.0;
  for (size_t t = 0; t < script.size(); ++t) {
    tracker.step(seq.flows[t], nullptr, seq.fromFirst[t], nullptr);
    worstCorner = std::max(worstCorner, worstCornerError(tracker.regions(), seq.truth[t + 1]));
  }
  std::printf("exact flow, anchored, 60 frames: worst corner error %.3f px\n", worstCorner);
  EXPECT_LE(worstCorner, 0.7);  // measured 0.566
}

// A feature that runs off on its own (here the mouth, 30 px down while the head
// stays) marks the anchor stale, and re-anchoring puts it back where the head's
// motion alone would have it.
TEST(RegionTracker, ReanchoringPutsADriftedFeatureBack) {
  const FaceRegions start = facsimile::testing::megamindRegions();
  RegionTracker tracker(start, 440, 330);
  ImageF flow(440, 330, 2);
  const RegionPixels mouth = rasterize(start[RegionId::Mouth], 440, 330);
  for (const Pixel& p : mouth.pixels) flow.at(p.x, p.y, 1) = 30.0f;
  tracker.step(flow, nullptr, flow, nullptr);
  EXPECT_GT(tracker.regions()[RegionId::Mouth][0].y, start[RegionId::Mouth][0].y + 25.0);
  ASSERT_TRUE(tracker.anchorStale());
  tracker.reanchor();
  EXPECT_LT(worstCornerError(tracker.regions(), start), 1e-6);  // the head did not move
  EXPECT_LT(worstCornerError(tracker.anchor(), start), 1e-6);
  EXPECT_FALSE(tracker.anchorStale());
}

// The photometric staleness check: the exact flow of an expression (features moving
// on their own over 60 frames, skin following) carries the anchor onto every frame,
// so the anchor never goes stale, however far the features move; the same frames
// with the flow of nothing (a flow that lost the motion) leave a large mismatch
// once the expression is under way, and mark the anchor stale.
TEST(RegionTracker, AnchorGoesStaleWhenItsFlowNoLongerMatchesNotWithExpression) {
  const ImageF face = facsimile::testing::megamindFace(30);
  const auto script = facsimile::testing::expressionScript(60);
  const auto seq = facsimile::testing::makeRegionSequence(face, facsimile::testing::megamindRegions(), script, 6.0);
  RegionTracker tracker(seq.truth[0], face.width, face.height);
  double worstFollowing = 0.0;
  for (size_t t = 0; t < script.size(); ++t) {
    tracker.step(seq.flows[t], nullptr, seq.fromFirst[t], nullptr);
    EXPECT_TRUE(std::isnan(tracker.anchorMismatch()));  // not checked yet this step
    tracker.checkAnchor(seq.frames[0], seq.frames[t + 1], seq.fromFirst[t]);
    worstFollowing = std::max(worstFollowing, tracker.anchorMismatch());
    EXPECT_FALSE(tracker.anchorStale()) << "frame " << t + 1;
  }
  const ImageF still(face.width, face.height, 2);  // zero flow
  const double lost = anchorMismatch(seq.frames[0], seq.frames.back(), still, seq.truth[0][RegionId::Face]);
  std::printf("anchor mismatch, grey levels: exact flow worst %.3f, zero flow at the end %.3f (stale above %.1f)\n",
              worstFollowing, lost, RegionTracker::kStaleMismatch);
  EXPECT_LT(worstFollowing, 1.0);  // measured 0.50: the frames are resampled, the flow exact
  EXPECT_GT(lost, 2.0 * RegionTracker::kStaleMismatch);

  RegionTracker blind(seq.truth[0], face.width, face.height);
  blind.step(still, nullptr, still, nullptr);
  blind.checkAnchor(seq.frames[0], seq.frames.back(), still);
  EXPECT_TRUE(blind.anchorStale());
  blind.reanchor();
  EXPECT_TRUE(std::isnan(blind.anchorMismatch()));
  EXPECT_FALSE(blind.anchorStale());
  EXPECT_THROW(blind.checkAnchor(ImageF(10, 10, 1), seq.frames.back(), still), Error);

  // The step with the check in one (the check beside the fits) is the two calls.
  RegionTracker apart(seq.truth[0], face.width, face.height), together(seq.truth[0], face.width, face.height);
  for (size_t t = 0; t < script.size(); t += 10) {
    apart.step(seq.flows[t], nullptr, seq.fromFirst[t], nullptr);
    apart.checkAnchor(seq.frames[0], seq.frames[t + 1], seq.fromFirst[t]);
    together.step(seq.flows[t], nullptr, seq.fromFirst[t], nullptr, seq.frames[0], seq.frames[t + 1]);
    EXPECT_EQ(together.anchorMismatch(), apart.anchorMismatch()) << "frame " << t + 1;
    for (RegionId id : kRegions)
      for (size_t i = 0; i < apart.regions()[id].size(); ++i) {
        EXPECT_EQ(together.regions()[id][i].x, apart.regions()[id][i].x);
        EXPECT_EQ(together.regions()[id][i].y, apart.regions()[id][i].y);
      }
  }
  EXPECT_THROW(together.step(still, nullptr, still, nullptr, ImageF(10, 10, 1), seq.frames.back()), Error);
}

TEST(RegionTracker, RefusesBadInitialRegions) {
  FaceRegions r = facsimile::testing::megamindRegions();
  r[RegionId::Mouth][2] = {500, 228};
  EXPECT_THROW(RegionTracker(r, 440, 330), InputError);
}

class RegionsFile : public ::testing::Test {
 protected:
  std::string write(const std::string& text) {
    const std::string path = ::testing::TempDir() + "regions_test.json";
    std::ofstream(path) << text;
    return path;
  }
  std::string errorOf(const std::string& text) {
    try {
      readRegionsFile(write(text), 440, 330);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  std::string valid() { return regionsToJson(facsimile::testing::megamindRegions()).dump(); }
};

TEST_F(RegionsFile, RoundTrips) {
  const FaceRegions back = readRegionsFile(write(valid()), 440, 330);
  EXPECT_EQ(worstCornerError(back, facsimile::testing::megamindRegions()), 0.0);
}

TEST_F(RegionsFile, NamesWhatIsWrong) {
  EXPECT_NE(errorOf("{\"face\": [[1, 2]").find("malformed JSON"), std::string::npos);
  EXPECT_NE(errorOf("[1, 2]").find("expected an object"), std::string::npos);
  auto json = nlohmann::json::parse(valid());
  json["nose"] = json["mouth"];
  EXPECT_NE(errorOf(json.dump()).find("unknown region 'nose'"), std::string::npos);
  json = nlohmann::json::parse(valid());
  json.erase("brow_left");
  EXPECT_NE(errorOf(json.dump()).find("'brow_left' is missing"), std::string::npos);
  json = nlohmann::json::parse(valid());
  json["eye_left"].erase(0);
  EXPECT_NE(errorOf(json.dump()).find("'eye_left' needs 4 corners"), std::string::npos);
  json = nlohmann::json::parse(valid());
  json["mouth"][1] = {900, 20};
  EXPECT_NE(errorOf(json.dump()).find("'mouth' lies outside the 440x330 image"), std::string::npos);
  json = nlohmann::json::parse(valid());
  json["eye_right"] = {{100, 100}, {104, 100}, {104, 103}, {100, 103}};
  const std::string small = errorOf(json.dump());
  EXPECT_NE(small.find("'eye_right' covers"), std::string::npos) << small;
  EXPECT_NE(small.find("fewer than the 30"), std::string::npos) << small;
  json = nlohmann::json::parse(valid());
  std::swap(json["face"][2], json["face"][3]);  // Z order: the quad crosses itself
  EXPECT_NE(errorOf(json.dump()).find("'face': its 4 corners must be top-left, top-right"), std::string::npos);
  json = nlohmann::json::parse(valid());
  json["face"][0] = {"a", 1};
  EXPECT_NE(errorOf(json.dump()).find("point 0 is not [x, y]"), std::string::npos);
  EXPECT_NE(errorOf("").find("malformed JSON"), std::string::npos);
  try {
    readRegionsFile("/nonexistent/regions.json", 440, 330);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--regions '/nonexistent/regions.json': no such file"), std::string::npos);
  }
}
