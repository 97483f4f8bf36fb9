// What the CLI tests (cli_test.cpp, track_cli_test.cpp) share: the facsimile binary
// run as a child process (fork/exec, no shell) in a fresh folder, its exit code and
// output captured, the checks on a refusal and a success, and small image inputs.
//
// A refusal must be the expected exit code, exactly one stderr line "facsimile: ..."
// naming what is wrong, (usually) nothing on stdout, and no signal. Children run with
// FACSIMILE_VALIDATE=1 unless told otherwise, so a Vulkan validation error in any GPU
// path shows up on their stderr and fails the test.
//
// The binary run is FACSIMILE_CLI, a compile definition of each test that uses this.
#pragma once

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <opencv2/core.hpp>
#include <ostream>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace facsimile::testing::cli {

namespace fs = std::filesystem;

// The CLI's exit code for bad input.
constexpr int kBadInput = 1;

// The child's environment: ours, with FACSIMILE_VALIDATE=1, and any changes made.
class Environment {
 public:
  Environment();
  Environment& set(const std::string& name, const std::string& value);
  Environment& unset(const std::string& name);
  [[nodiscard]] std::vector<std::string> entries() const;

 private:
  std::map<std::string, std::string> vars_;
};

struct RunOptions {
  Environment env;
  rlim_t addressSpaceBytes = 0;  // RLIMIT_AS for the child (sanitized: its largest allocation); 0: none
  // A signal (SIGINT, SIGTERM) sent to the child once its stderr shows a progress line
  // ("track: "); 0 sends none.
  int signalOnProgress = 0;
  // How long the child may run before it is killed: far above any case but the
  // closed loop's (seconds), so that a hung CLI fails its test instead of the run.
  std::chrono::seconds timeout{120};
};

struct Result {
  std::string command;
  bool exited = false;
  int exitCode = -1;
  int signal = 0;
  bool timedOut = false;
  std::string out, err;
};

// The command, how it ended, and everything it printed.
std::ostream& operator<<(std::ostream& os, const Result& r);

std::string readAll(const fs::path& path);
// Writes `bytes` as they are (fails the test if it cannot).
void writeBytes(const fs::path& path, const std::string& bytes);

// A fresh folder per test, under ::testing::TempDir() and named `prefix`-XXXXXX: work/
// is the child's working directory (and the only place it may write), io/ holds the
// captured stdout and stderr.
class Scratch {
 public:
  explicit Scratch(const std::string& prefix = "facsimile-cli");
  ~Scratch();
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;

  [[nodiscard]] fs::path dir() const { return root_ / "work"; }
  [[nodiscard]] fs::path path(const std::string& name) const { return dir() / name; }

  // Everything under work/, hidden entries (temporaries) and sub-folders included.
  [[nodiscard]] std::set<std::string> files() const;

  // Runs FACSIMILE_CLI with `args` in work/, stdin from /dev/null; a child still
  // running after two minutes is killed (and the result says so).
  [[nodiscard]] Result run(const std::vector<std::string>& args, const RunOptions& options = {}) const;

 private:
  fs::path root_;
};

// Exit `code` and stderr exactly one line that starts "facsimile: " and contains
// every one of `mentions`; with `quiet`, nothing on stdout either.
::testing::AssertionResult failedWith(const Result& r, int code, const std::vector<std::string>& mentions, bool quiet);

// Runs `args`, expects a quiet refusal as above, and that the folder is exactly as
// before (no output folder, no file, no temporary).
void expectRefusal(const Scratch& scratch, const std::vector<std::string>& args, int code,
                   const std::vector<std::string>& mentions, const RunOptions& options = {});

// Exit 0 and an empty stderr.
::testing::AssertionResult succeeded(const Result& r);

// --- inputs -------------------------------------------------------------------

// Smooth noise at two scales, stretched to 20..235: texture at every pixel, so the
// flow is defined everywhere. Fixed seed.
cv::Mat texture(int width, int height, std::uint64_t seed);

// frame2(x) = frame1(x - d): the true flow from frame 1 to frame 2 is +d everywhere
// (facsimile's convention I1(x) = I2(x + U)).
cv::Mat shifted(const cv::Mat& image, double dx, double dy);

// `image` as 8-bit (fails the test if it cannot be written).
void writePng(const fs::path& path, const cv::Mat& image);

// The path of opencv-doc's examples/data/`name`; a missing file fails the test,
// naming it as test `kind` with the install hint.
std::string opencvData(const std::string& name, std::string_view kind = "data");

}  // namespace facsimile::testing::cli
