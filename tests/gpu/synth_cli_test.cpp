// `facsimile synth` as a user meets it, run as a child process (tests/cli/cli_support.h):
// its refusals before any work (one line, nothing left behind) and what a run leaves —
// the frame count, 440×330 single-channel 8-bit frames, a truth_aus.csv whose header is
// aus.csv's (the one writer, track/track_outputs.h) and whose curve is the scripted one,
// and a regions.json that `track --regions` accepts. Labelled gpu: it renders on lavapipe.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_support.h"
#include "cli/progress_lines.h"

namespace facsimile::cli {
namespace {

using namespace facsimile::testing::cli;
namespace fs = std::filesystem;

constexpr const char* kScratchPrefix = "facsimile-synth";

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) {
    while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
    out.push_back(cell);
  }
  return out;
}

int column(const std::vector<std::string>& header, const std::string& name) {
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  ADD_FAILURE() << "no column " << name;
  return 0;
}

TEST(CliSynthRefusal, BadArguments) {
  Scratch scratch(kScratchPrefix);
  expectRefusal(scratch, {"synth", "--sequence", "anger", "-o", "out"}, kBadInput, {"--sequence 'anger'", "surprise"});
  expectRefusal(scratch, {"synth", "--sequence", "smile", "--frames", "1", "-o", "out"}, kBadInput, {"--frames 1"});
  expectRefusal(scratch, {"synth", "--sequence", "smile", "--frames", "-4", "-o", "out"}, kBadInput, {"--frames -4"});
  expectRefusal(scratch, {"synth", "--sequence", "smile"}, 2, {"--output"});
  expectRefusal(scratch, {"synth", "-o", "out"}, 2, {"--sequence"});
  expectRefusal(scratch, {"synth", "--sequence", "smile", "--size", "440x0", "-o", "out"}, kBadInput,
                {"--size '440x0'"});
  expectRefusal(scratch, {"synth", "--sequence", "smile", "--face-height", "20", "-o", "out"}, kBadInput,
                {"--face-height 20"});
  expectRefusal(scratch, {"synth", "--sequence", "smile", "--face-height", "400", "-o", "out"}, kBadInput,
                {"--face-height 400", "440x330"});
}

TEST(CliSynthRefusal, UnwritableFolder) {
  Scratch scratch(kScratchPrefix);
  writeBytes(scratch.path("taken"), "a file, not a folder\n");
  const auto before = scratch.files();
  const Result r = scratch.run({"synth", "--sequence", "blink", "-o", "taken"});
  EXPECT_TRUE(failedWith(r, kBadInput, {"-o 'taken'", "not a folder"}, true)) << r;
  const Result below = scratch.run({"synth", "--sequence", "blink", "-o", "taken/out"});
  EXPECT_TRUE(failedWith(below, kBadInput, {"-o 'taken/out'", "not a folder"}, true)) << below;
  EXPECT_EQ(scratch.files(), before);
}

TEST(CliSynth, WritesFramesTruthAndRegions) {
  Scratch scratch(kScratchPrefix);
  constexpr int kFrames = 12;
  const Result r = scratch.run({"synth", "--sequence", "blink", "--frames", std::to_string(kFrames), "-o", "out"});
  ASSERT_TRUE(succeeded(r)) << r;
  const fs::path out = scratch.path("out");

  // Frames 0001..0012, 440×330, one 8-bit channel, not blank.
  int count = 0;
  for (const auto& entry : fs::directory_iterator(out / "frames")) {
    (void)entry;
    ++count;
  }
  EXPECT_EQ(count, kFrames);
  for (int k : {1, kFrames}) {
    char name[16];
    std::snprintf(name, sizeof name, "%04d.png", k);
    const cv::Mat frame = cv::imread((out / "frames" / name).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(frame.empty()) << name;
    EXPECT_EQ(frame.cols, 440);
    EXPECT_EQ(frame.rows, 330);
    EXPECT_EQ(frame.type(), CV_8UC1) << name << ": expected a grey 8-bit frame";
    double lo = 0, hi = 0;
    cv::minMaxLoc(frame, &lo, &hi);
    EXPECT_GT(hi - lo, 100) << name << ": the face should be there, with contrast";
  }
  EXPECT_FALSE(fs::exists(out / "frames" / "0013.png"));

  // truth_aus.csv: aus.csv's header exactly, one row a frame, AU45 rising to 5
  // (the scripted blink, ×5) and with it each eye's closure, every other AU at 0.
  const auto truth = lines(readAll(out / "truth_aus.csv"));
  ASSERT_EQ(truth.size(), kFrames + 1u);
  // OpenFace's intensities and presences in its order, then the extras'.
  std::string expectedHeader = "frame, face_id, timestamp, confidence, success";
  const auto add = [&](const std::vector<std::string>& aus, const char* suffix) {
    for (const std::string& au : aus) expectedHeader += ", " + au + suffix;
  };
  add({"AU01", "AU02", "AU04", "AU05", "AU06", "AU07", "AU09", "AU10", "AU12", "AU14", "AU15", "AU17", "AU20", "AU23",
       "AU25", "AU26", "AU45"},
      "_r");
  add({"AU01", "AU02", "AU04", "AU05", "AU06", "AU07", "AU09", "AU10", "AU12", "AU14", "AU15", "AU17", "AU20", "AU23",
       "AU25", "AU26", "AU28", "AU45"},
      "_c");
  const std::vector<std::string> extras{"AU18",   "AU24",   "AU27",   "AU28",   "AU43",   "AU01_L",
                                        "AU01_R", "AU02_L", "AU02_R", "AU04_L", "AU04_R", "AU12_L",
                                        "AU12_R", "AU15_L", "AU15_R", "AU45_L", "AU45_R"};
  add(extras, "_r");
  // AU28's presence is already OpenFace's.
  for (const std::string& au : extras)
    if (au != "AU28") expectedHeader += ", " + au + "_c";
  EXPECT_EQ(truth[0], expectedHeader);
  const auto header = cells(truth[0]);
  const int au45 = column(header, "AU45_r"), au01 = column(header, "AU01_r");
  const int left = column(header, "AU45_L_r"), right = column(header, "AU45_R_r");
  double peak = 0;
  for (size_t i = 1; i < truth.size(); ++i) {
    const auto row = cells(truth[i]);
    ASSERT_EQ(row.size(), header.size()) << "row " << i;
    EXPECT_EQ(std::stoi(row[0]), static_cast<int>(i));
    EXPECT_EQ(row[4], "1");
    peak = std::max(peak, std::stod(row[au45]));
    EXPECT_EQ(std::stod(row[au01]), 0.0);
    EXPECT_EQ(row[left], row[au45]) << "row " << i << ": a blink shuts the left eye as it shuts both";
    EXPECT_EQ(row[right], row[au45]) << "row " << i;
  }
  EXPECT_NEAR(peak, 5.0, 1e-3);
  EXPECT_EQ(std::stod(cells(truth[1])[au45]), 0.0) << "the sequence starts neutral";

  // regions.json: the six regions, the subject's left eye on the image's right, and
  // track accepts it on these frames.
  const auto regions = nlohmann::json::parse(readAll(out / "regions.json"));
  for (const char* name : {"face", "eye_left", "eye_right", "brow_left", "brow_right", "mouth"})
    EXPECT_TRUE(regions.contains(name)) << name;
  EXPECT_GT(regions["eye_left"][0][0].get<double>(), regions["eye_right"][0][0].get<double>());
  EXPECT_LT(regions["brow_left"][0][1].get<double>(), regions["eye_left"][0][1].get<double>());
  EXPECT_GT(regions["mouth"][0][1].get<double>(), regions["eye_left"][2][1].get<double>());
  const Result tracked = scratch.run({"track", "out/frames", "-o", "tracked", "--regions", "out/regions.json",
                                      "--neutral-frames", "5"});
  ASSERT_TRUE(trackSucceeded(tracked)) << tracked;  // track prints progress lines on stderr
  EXPECT_EQ(lines(readAll(scratch.path("tracked") / "aus.csv"))[0], truth[0])
      << "truth_aus.csv and track's aus.csv must share one layout";
}

// Written again, shorter, into the same folder: no frame of the longer run is left
// for `track frames/` to read.
TEST(CliSynth, RewritingAFolderLeavesNoStaleFrames) {
  Scratch scratch(kScratchPrefix);
  ASSERT_TRUE(succeeded(scratch.run({"synth", "--sequence", "smile", "--frames", "6", "-o", "out"})));
  ASSERT_TRUE(succeeded(scratch.run({"synth", "--sequence", "smile", "--frames", "3", "-o", "out"})));
  int count = 0;
  for (const auto& entry : fs::directory_iterator(scratch.path("out") / "frames")) (void)entry, ++count;
  EXPECT_EQ(count, 3);
  EXPECT_EQ(lines(readAll(scratch.path("out") / "truth_aus.csv")).size(), 4u);
}

// A one-sided AU's truth: its own side's column at its intensity, the other side's at
// none, and the AU's own column (both sides) at their mean — as the tracker reads it.
TEST(CliSynth, AOneSidedAuMovesItsSideAndHalfTheAu) {
  Scratch scratch(kScratchPrefix);
  ASSERT_TRUE(succeeded(scratch.run({"synth", "--sequence", "AU12_L", "-o", "out"})));
  const auto truth = lines(readAll(scratch.path("out") / "truth_aus.csv"));
  ASSERT_EQ(truth.size(), 51u);
  const auto header = cells(truth[0]);
  const auto hold = cells(truth[25]);  // frame 25: held at full intensity from 20 to 30
  EXPECT_EQ(hold[column(header, "AU12_L_r")], "5.00");
  EXPECT_EQ(hold[column(header, "AU12_R_r")], "0.00");
  EXPECT_EQ(hold[column(header, "AU12_r")], "2.50");
  EXPECT_EQ(hold[column(header, "AU12_c")], "1");
  EXPECT_EQ(hold[column(header, "AU15_L_r")], "0.00");
}

}  // namespace
}  // namespace facsimile::cli
