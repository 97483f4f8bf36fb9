// The closed loop of issue 5, end to end: `facsimile demo` (a child process, as a
// user runs it) renders surprise, smile and blink on the 3D face at three face sizes
// (issue 18: 120 px in 440×330, 297 px in 440×330, 700 px in 1920×1080), tracks each from
// its known first-frame regions and scores the AUs it read against the truth; this
// test reads the numbers back from DIR/demo.json and holds them to the targets —
// correlation ≥ 0.9 for every driven AU the tracker reads, no AU that was not driven
// above 1.0 (0-5), every frame tracked.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/cli_support.h"

namespace facsimile::cli {
namespace {

using namespace facsimile::testing::cli;

constexpr double kTargetCorrelation = 0.9;
constexpr double kTargetLeakage = 1.0;

TEST(DemoLoop, TargetsOnTheThreeSequencesAtThreeFaceSizes) {
  Scratch scratch("facsimile-demo");
  const Result r = scratch.run({"demo", "-o", "demo"});
  ASSERT_TRUE(succeeded(r)) << r;
  std::printf("%s", r.out.c_str());
  const auto report = nlohmann::json::parse(readAll(scratch.path("demo") / "demo.json"));
  for (const char* size : {"small", "default", "large"}) {
    for (const char* name : {"surprise", "smile", "blink"}) {
      SCOPED_TRACE(std::string(size) + " " + name);
      ASSERT_TRUE(report["sizes"].contains(size));
      ASSERT_TRUE(report["sizes"][size]["sequences"].contains(name));
      const auto& s = report["sizes"][size]["sequences"][name];
      EXPECT_EQ(s["tracked_frames"].get<int>(), s["frames"].get<int>()) << "every frame should keep its face";
      int read = 0;
      for (const auto& d : s["driven"]) {
        if (!d["read"].get<bool>()) continue;  // AU06: the tracker has no column
        ++read;
        const std::string au = d["au"];
        ASSERT_FALSE(d["correlation"].is_null()) << au << ": a flat recovered curve";
        const double rho = d["correlation"];
        std::printf("%-9s %s r = %.3f (target %.2f)\n", name, au.c_str(), rho, kTargetCorrelation);
        EXPECT_GE(rho, kTargetCorrelation) << au;
      }
      EXPECT_GE(read, 1) << "every sequence drives an AU the tracker reads";
      const double leak = s["leak"];
      std::printf("%-9s leakage %s %.2f (target <= %.1f)\n", name, s["leak_au"].get<std::string>().c_str(), leak,
                  kTargetLeakage);
      EXPECT_LE(leak, kTargetLeakage) << s["leak_au"].get<std::string>();
    }
  }
}

// The closed loop is a check: a run that misses a target (here a flow with one level
// and a one-pixel search, too narrow for the smile's lips) exits 1 with one line, its
// files and demo.json written whole all the same.
TEST(DemoLoop, AMissedTargetFailsTheRun) {
  Scratch scratch("facsimile-demo-missed");
  const Result r = scratch.run({"demo", "-o", "demo", "--sizes", "default", "--sequences", "smile", "--length-scale",
                                "0.3", "--set", "levels=1,N=1"});
  EXPECT_TRUE(failedWith(r, 1, {"targets were not all met", "are complete"}, false));
  EXPECT_NE(r.out.find("MISSED"), std::string::npos) << r.out;
  const auto report = nlohmann::json::parse(readAll(scratch.path("demo") / "demo.json"));
  EXPECT_FALSE(report["all_met"].get<bool>());
  EXPECT_TRUE(std::filesystem::exists(scratch.path("demo/default/smile/track/aus.csv")));
}

// Issue 20: every AU sequence `demo --all-aus` runs (the face of each AU aus.csv has
// a column for alone, FACS' combinations and one side alone), tracked at the close-up
// size: each AU the sequence drives read at r >= 0.9 and no other above 1.0.
TEST(DemoLoop, EveryAuSequenceIsMet) {
  Scratch scratch("facsimile-demo-aus");
  // 34 sequences: 47 s on one 2-core VM, 93 s on another, and more beside another test.
  RunOptions options;
  options.timeout = std::chrono::seconds(900);
  const Result r = scratch.run({"demo", "-o", "demo", "--sizes", "default", "--all-aus"}, options);
  ASSERT_TRUE(succeeded(r)) << r;
  const auto report = nlohmann::json::parse(readAll(scratch.path("demo") / "demo.json"));
  const auto& sequences = report["sizes"]["default"]["sequences"];
  std::vector<std::string> names;
  for (const auto& item : sequences.items()) names.push_back(item.key());
  // Each of OpenFace's AUs and each extra has a sequence of its own.
  for (const char* au : {"AU01", "AU02", "AU04", "AU05", "AU06", "AU07", "AU09", "AU10", "AU12", "AU14", "AU15",
                         "AU17", "AU20", "AU23", "AU25", "AU26", "AU28", "AU45", "AU18", "AU24", "AU27", "AU43",
                         "AU23+AU24", "AU12_L", "AU15_R"})
    EXPECT_TRUE(sequences.contains(au)) << au;
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const auto& s = sequences[name];
    EXPECT_EQ(s["tracked_frames"].get<int>(), s["frames"].get<int>());
    for (const auto& d : s["driven"]) {
      const std::string au = d["au"];
      ASSERT_TRUE(d["read"].get<bool>()) << au << " is not read";
      ASSERT_FALSE(d["correlation"].is_null()) << au << ": a flat recovered curve";
      const double rho = d["correlation"];
      std::printf("%-20s %-5s r = %.3f\n", name.c_str(), au.c_str(), rho);
      EXPECT_GE(rho, kTargetCorrelation) << au;
    }
    EXPECT_LE(s["leak"].get<double>(), kTargetLeakage) << s["leak_au"].get<std::string>();
    EXPECT_TRUE(s["met"].get<bool>());
  }
}

}  // namespace
}  // namespace facsimile::cli
