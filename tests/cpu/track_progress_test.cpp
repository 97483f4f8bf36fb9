// `track`'s progress on stderr (app/progress.h): on a terminal one redrawn line with
// a bar, frames, fps and time left, cleared at the end; elsewhere plain lines, one per
// tenth of the run (or every few seconds when the total is not known), never more.
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "app/progress.h"

namespace facsimile::app {
namespace {

// What a Progress wrote, through a temporary FILE*.
class Captured {
 public:
  Captured() : file_(std::tmpfile()) {}
  ~Captured() { std::fclose(file_); }
  [[nodiscard]] std::FILE* file() const { return file_; }
  [[nodiscard]] std::string text() const {
    std::fflush(file_);
    std::rewind(file_);
    std::string out;
    char buffer[4096];
    size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, file_)) > 0) out.append(buffer, n);
    return out;
  }
  [[nodiscard]] std::vector<std::string> lines() const {
    std::vector<std::string> out;
    std::istringstream in(text());
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
  }

 private:
  std::FILE* file_;
};

TEST(TrackProgress, PlainLinesEveryTenth) {
  Captured out;
  Progress progress(out.file(), false, 40, "track");
  for (int f = 1; f <= 40; ++f) progress.update(f, 0.1 * f);  // 10 fps
  progress.finish(40, 4.0);
  const std::vector<std::string> lines = out.lines();
  ASSERT_EQ(lines.size(), 10u) << out.text();
  EXPECT_EQ(lines[0], "track: 4/40 frames (10%), 10.0 fps, ETA 3.6 s, 0.4 s");
  EXPECT_EQ(lines[4], "track: 20/40 frames (50%), 10.0 fps, ETA 2.0 s, 2.0 s");
  EXPECT_EQ(lines[9], "track: 40/40 frames (100%), 10.0 fps, 4.0 s");
  EXPECT_EQ(out.text().find('\r'), std::string::npos) << "no terminal control in a log";
}

TEST(TrackProgress, PlainLinesOfASlowRunEveryFewSeconds) {
  Captured out;
  Progress progress(out.file(), false, 1000, "track");
  for (int f = 1; f <= 32; ++f) progress.update(f, 0.5 * f);  // 2 fps: a tenth takes 50 s
  progress.finish(32, 16.0);  // stopped early (a failure part-way)
  const std::vector<std::string> lines = out.lines();
  ASSERT_EQ(lines.size(), 4u) << out.text();  // at 5, 10 and 15 s, then where it stopped
  EXPECT_EQ(lines[0], "track: 10/1000 frames (1%), 2.0 fps, ETA 495.0 s, 5.0 s");
  EXPECT_EQ(lines[2], "track: 30/1000 frames (3%), 2.0 fps, ETA 485.0 s, 15.0 s");
  EXPECT_EQ(lines[3], "track: 32/1000 frames (3%), 2.0 fps, ETA 484.0 s, 16.0 s");
}

TEST(TrackProgress, FinishSaysNothingTwice) {
  Captured out;
  Progress progress(out.file(), false, 10, "track");
  for (int f = 1; f <= 10; ++f) progress.update(f, 0.1 * f);
  progress.finish(10, 1.0);
  const std::vector<std::string> lines = out.lines();
  ASSERT_EQ(lines.size(), 10u) << out.text();
  EXPECT_EQ(lines.back(), "track: 10/10 frames (100%), 10.0 fps, 1.0 s");
}

TEST(TrackProgress, UnknownTotal) {
  Captured out;
  Progress progress(out.file(), false, 0, "track");
  for (int f = 1; f <= 120; ++f) progress.update(f, 0.1 * f);
  progress.finish(120, 12.0);
  const std::vector<std::string> lines = out.lines();
  ASSERT_EQ(lines.size(), 3u) << out.text();
  EXPECT_EQ(lines[0], "track: 50 frames, 10.0 fps, 5.0 s");
  EXPECT_EQ(lines[2], "track: 120 frames, 10.0 fps, 12.0 s");
}

TEST(TrackProgress, TerminalBarRedrawnAndCleared) {
  Captured out;
  Progress progress(out.file(), true, 10, "track");
  for (int f = 1; f <= 10; ++f) progress.update(f, 0.05 * f);  // 20 fps: redrawn every other frame
  progress.finish(10, 0.5);
  const std::string text = out.text();
  EXPECT_EQ(text.find('\n'), std::string::npos) << "a bar never scrolls the terminal";
  EXPECT_NE(text.find("\rtrack: [###...........................] 1/10 frames (10%), 20.0 fps, ETA 0.5 s\033[K"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("[##############################] 10/10 frames (100%)"), std::string::npos) << text;
  EXPECT_EQ(text.substr(text.size() - 4), "\r\033[K") << "the bar is cleared for the summary";
  // Throttled: 10 updates over half a second draw 5 or 6 times, not 10.
  size_t draws = 0;
  for (size_t at = text.find("track: ["); at != std::string::npos; at = text.find("track: [", at + 1)) ++draws;
  EXPECT_GE(draws, 5u);
  EXPECT_LE(draws, 6u);
}

}  // namespace
}  // namespace facsimile::app
