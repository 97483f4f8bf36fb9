// The tracking pipeline as a library (track/track_run.h, issue 18): a program of its
// own gives trackVideo its sinks and an observer, and gets every frame, in order, in
// the input's pixels — here a 640×480 synthetic smile whose first regions are known;
// a sink that fails part-way stops the run with one line naming the frame, after
// every sink was finished with the frames before.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <unistd.h>
#include <vector>

#include "core/error.h"
#include "fit/face_source.h"
#include "flow/params.h"
#include "motion/aus_csv.h"
#include "motion/regions_json.h"
#include "support/gpu_test.h"
#include "synth/au_timeline.h"
#include "synth/synth_folder.h"
#include "track/sinks/csv_sink.h"
#include "track/sinks/finishing_room_sink.h"
#include "track/sinks/regions_json_sink.h"
#include "track/track_run.h"

namespace facsimile::track {
namespace {

namespace fs = std::filesystem;

constexpr int kFrames = 12, kWidth = 640, kHeight = 480;

// What a sink saw.
struct Seen {
  std::vector<int> frames;
  std::vector<bool> success;
  std::vector<motion::FaceRegions> regions;
  int finished = 0;
};

class RecordingSink final : public TrackSink {
 public:
  RecordingSink(Seen& seen, int failAt, std::string name = "memory", bool finishFails = false, bool drops = false)
      : seen_(&seen), failAt_(failAt), name_(std::move(name)), finishFails_(finishFails), drops_(drops) {}
  void write(const TrackedFrame& frame, StageTimes&) override {
    if (frame.index == failAt_) throw InputError("the recording sink fails at frame " + std::to_string(failAt_));
    seen_->frames.push_back(frame.index);
    seen_->success.push_back(frame.success());
    seen_->regions.push_back(frame.success() ? *frame.regions : motion::FaceRegions{});
    EXPECT_EQ(frame.colour->cols, kWidth);
    EXPECT_EQ(frame.colour->rows, kHeight);
  }
  void finish(StageTimes&) override {
    ++seen_->finished;
    if (finishFails_) throw InputError("'" + name_ + "': could not be closed");
  }
  bool dropLastFrame() override {
    if (drops_) seen_->frames.pop_back();
    return drops_;
  }
  [[nodiscard]] std::vector<std::string> files() const override { return {name_}; }

 private:
  Seen* seen_;
  int failAt_;
  std::string name_;
  bool finishFails_;
  bool drops_;
};

struct Events final : TrackObserver {
  int total = -1, last = -1;
  std::vector<int> frames;
  void started(int expected) override { total = expected; }
  void written(int frame, double) override { frames.push_back(frame); }
  void ended(int written, double) override { last = written; }
};

// The one line a run that must fail stops with ("" and a test failure if it does not).
std::string failureOf(const TrackSettings& settings, const SinkFactory& sinks, TrackObserver* observer = nullptr) {
  try {
    trackVideo(settings, sinks, observer);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "the run should have failed";
  return "";
}

class TrackRun : public testing::GpuTest {
 protected:
  static void SetUpTestSuite() {
    folder_ = fs::temp_directory_path() / ("facsimile-track-run-" + std::to_string(::getpid()));
    synth::SynthFraming framing;
    framing.width = kWidth;
    framing.height = kHeight;
    framing.faceHeight = 300.0;
    synth::writeSynthFolder(testing::gpuContext(), fit::loadFace(fit::FaceSource{}),
                            synth::scriptedTimeline(synth::Sequence::Smile, kFrames), folder_.string(), framing);
  }
  static void TearDownTestSuite() {
    std::error_code ignored;
    fs::remove_all(folder_, ignored);
  }
  static TrackSettings settings() {
    TrackSettings s;
    s.input = (folder_ / "frames").string();
    s.regions = (folder_ / "regions.json").string();
    s.flow = flow::preset("facsimile");
    s.neutralFrames = 3;
    s.fps = synth::kFrameRate;
    s.flowContext = &testing::gpuContext();
    return s;
  }
  static SinkFactory recording(Seen& seen, int failAt = 0) {
    return [&seen, failAt](const TrackStream& stream, const FaceAnimator&) {
      EXPECT_EQ(stream.frameSize, cv::Size(kWidth, kHeight));
      std::vector<std::unique_ptr<TrackSink>> sinks;
      sinks.push_back(std::make_unique<RecordingSink>(seen, failAt));
      return sinks;
    };
  }
  static fs::path folder_;
};
fs::path TrackRun::folder_;

TEST_F(TrackRun, HandsEveryFrameToItsSinksInTheInputsPixels) {
  Seen seen;
  Events events;
  const TrackSummary summary = trackVideo(settings(), recording(seen), &events);
  EXPECT_EQ(summary.frames, kFrames);
  EXPECT_EQ(summary.withFace, kFrames);
  EXPECT_EQ(summary.files, std::vector<std::string>{"memory"});
  EXPECT_EQ(seen.finished, 1);
  std::vector<int> all;
  for (int f = 1; f <= kFrames; ++f) all.push_back(f);
  EXPECT_EQ(seen.frames, all);
  EXPECT_EQ(events.frames, all);
  EXPECT_EQ(events.total, kFrames);
  EXPECT_EQ(events.last, kFrames);
  // The first frame's regions are the given ones, through the face frame and back;
  // the head holds still, so the face quad stays where it was (a smile moves the
  // mouth, not the face's corners).
  const motion::FaceRegions given = motion::readRegionsFile(settings().regions, kWidth, kHeight);
  ASSERT_EQ(seen.success, std::vector<bool>(kFrames, true));
  for (size_t r = 0; r < given.outlines.size(); ++r)
    for (size_t i = 0; i < given.outlines[r].size(); ++i) {
      EXPECT_NEAR(seen.regions.front().outlines[r][i].x, given.outlines[r][i].x, 1e-3);
      EXPECT_NEAR(seen.regions.front().outlines[r][i].y, given.outlines[r][i].y, 1e-3);
    }
  const auto& first = given[motion::RegionId::Face];
  const auto& last = seen.regions.back()[motion::RegionId::Face];
  for (size_t i = 0; i < first.size(); ++i) {
    EXPECT_NEAR(last[i].x, first[i].x, 1.5) << "face corner " << i;
    EXPECT_NEAR(last[i].y, first[i].y, 1.5) << "face corner " << i;
  }
}

TEST_F(TrackRun, ASinkThatFailsStopsTheRunNamingTheFrame) {
  Seen seen;
  Events events;
  const std::string what = failureOf(settings(), recording(seen, 5), &events);
  EXPECT_NE(what.find("track stopped at frame 5"), std::string::npos) << what;
  EXPECT_NE(what.find("the recording sink fails at frame 5"), std::string::npos) << what;
  EXPECT_NE(what.find("its outputs hold frames 1-4"), std::string::npos) << what;
  EXPECT_EQ(seen.frames, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(seen.finished, 1) << "every sink is finished with the frames before";
  EXPECT_EQ(events.last, 4);
}

// A write failing part-way through a frame: the sinks before the one that failed take
// that frame back where they can (the CSVs), and the message names those that keep
// it; a sink whose finish fails is named with why, the others still finished.
TEST_F(TrackRun, AFailureNamesWhatEachFileHolds) {
  Seen dropping, first, second, third;
  const SinkFactory sinks = [&](const TrackStream&, const FaceAnimator&) {
    std::vector<std::unique_ptr<TrackSink>> made;
    made.push_back(std::make_unique<RecordingSink>(dropping, 0, "dropping.csv", false, /*drops=*/true));
    made.push_back(std::make_unique<RecordingSink>(first, 0, "first.csv"));
    made.push_back(std::make_unique<RecordingSink>(second, 5, "second.json"));
    made.push_back(std::make_unique<RecordingSink>(third, 0, "third.mp4", /*finishFails=*/true));
    return made;
  };
  const std::string what = failureOf(settings(), sinks);
  EXPECT_NE(what.find("its outputs hold frames 1-4 (first.csv frame 5 too), except third.mp4 (could not be closed)"),
            std::string::npos)
      << what;
  EXPECT_EQ(dropping.frames, (std::vector<int>{1, 2, 3, 4})) << "a sink that can takes the frame back";
  EXPECT_EQ(first.frames, (std::vector<int>{1, 2, 3, 4, 5}));
  EXPECT_EQ(second.frames, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(third.frames, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(dropping.finished + first.finished + second.finished + third.finished, 4) << "every sink is finished";

  // All frames read, one file not finished.
  Seen whole, unfinished;
  const SinkFactory closing = [&](const TrackStream&, const FaceAnimator&) {
    std::vector<std::unique_ptr<TrackSink>> made;
    made.push_back(std::make_unique<RecordingSink>(unfinished, 0, "video.mp4", /*finishFails=*/true));
    made.push_back(std::make_unique<RecordingSink>(whole, 0, "aus.csv"));
    return made;
  };
  const std::string closed = failureOf(settings(), closing);
  EXPECT_NE(closed.find("track read all " + std::to_string(kFrames) + " frames"), std::string::npos) << closed;
  EXPECT_NE(closed.find("its outputs hold every frame, except video.mp4 (could not be closed)"), std::string::npos)
      << closed;
  EXPECT_EQ(whole.finished, 1) << "the sink after the one that failed is finished too";
}

// regions.json takes back the frame a later file could not keep: it ends, whole, where
// that file does, and the message names no file as keeping the frame.
TEST_F(TrackRun, RegionsJsonTakesTheFrameBack) {
  const fs::path out = folder_ / "regions_back";
  fs::create_directories(out);
  const std::string path = (out / "regions.json").string();
  Seen later;
  const SinkFactory sinks = [&](const TrackStream&, const FaceAnimator&) {
    std::vector<std::unique_ptr<TrackSink>> made;
    made.push_back(std::make_unique<RegionsJsonSink>(path));
    made.push_back(std::make_unique<RecordingSink>(later, 5, "later.mp4"));
    return made;
  };
  const std::string what = failureOf(settings(), sinks);
  EXPECT_TRUE(what.ends_with("its outputs hold frames 1-4")) << what;
  std::ifstream in(path);
  const nlohmann::json json = nlohmann::json::parse(in);  // whole JSON, or this throws
  ASSERT_EQ(json["frames"].size(), 4u);
  for (int f = 0; f < 4; ++f) EXPECT_EQ(json["frames"][f]["frame"].get<int>(), f + 1);
  // --regions reads it back: its first frame's regions.
  EXPECT_NO_THROW(motion::readRegionsFile(path, kWidth, kHeight));
}

// A disk filling up: the run stops at a whole frame while it still has room, and
// every file ends, whole, at the frame before.
TEST_F(TrackRun, ADiskFillingUpStopsTheRunWithEveryFileWhole) {
  const fs::path out = folder_ / "filling";
  fs::create_directories(out);
  auto free = std::make_shared<std::uint64_t>(6'000'000);
  const auto disk = [free](const std::string&) { return std::optional<std::uint64_t>(*free -= 300'000); };
  const SinkFactory sinks = [&](const TrackStream& stream, const FaceAnimator&) {
    std::vector<std::unique_ptr<TrackSink>> made;
    made.push_back(std::make_unique<FinishingRoomSink>(out.string(), disk));
    made.push_back(std::make_unique<CsvSink>(out.string(), stream.fps));
    made.push_back(std::make_unique<RegionsJsonSink>((out / "regions.json").string()));
    return made;
  };
  int stoppedAt = 0;
  const std::string what = failureOf(settings(), sinks);
  ASSERT_EQ(std::sscanf(what.c_str(), "track stopped at frame %d", &stoppedAt), 1) << what;
  EXPECT_NE(what.find("its disk is nearly full"), std::string::npos) << what;
  EXPECT_TRUE(what.ends_with("its outputs hold frames 1-" + std::to_string(stoppedAt - 1))) << what;
  ASSERT_GT(stoppedAt, 2);
  ASSERT_LT(stoppedAt, kFrames);
  std::ifstream in(out / "regions.json");
  EXPECT_EQ(nlohmann::json::parse(in)["frames"].size(), static_cast<size_t>(stoppedAt - 1));
  const motion::AusTable aus = motion::readAusCsv((out / "aus.csv").string());
  EXPECT_EQ(aus.success.size(), static_cast<size_t>(stoppedAt - 1));
}

}  // namespace
}  // namespace facsimile::track
