// `facsimile track`'s stderr as the track CLI tests read it: the plain progress lines
// (app/progress.h, when stderr is not a terminal) apart from everything else, which
// must be empty on a success and one "facsimile: ..." line on a failure.
#pragma once

#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_support.h"

namespace facsimile::testing::cli {

struct SplitStderr {
  std::vector<std::string> progress;  // "track: 6/6 frames (100%), 11.0 fps, 0.5 s", ...
  std::string rest;                   // every other line, with its '\n'
};

inline SplitStderr splitProgress(const std::string& err) {
  static const std::regex kProgress(
      R"(track: \d+(/\d+ frames \(\d+%\)| frames), \d+\.\d fps(, ETA \d+\.\d s)?, \d+\.\d s)");
  SplitStderr s;
  std::istringstream in(err);
  for (std::string line; std::getline(in, line);) {
    if (std::regex_match(line, kProgress)) s.progress.push_back(line);
    else s.rest += line + "\n";
  }
  return s;
}

// The result with the progress lines taken out of stderr, for failedWith().
inline Result withoutProgress(Result r) {
  r.err = splitProgress(r.err).rest;
  return r;
}

// Exit 0, and nothing on stderr but progress lines (OpenCV's own warnings included).
inline ::testing::AssertionResult trackSucceeded(const Result& r) {
  if (r.exited && r.exitCode == 0 && splitProgress(r.err).rest.empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "expected exit 0 and nothing on stderr but progress lines\n" << r;
}

}  // namespace facsimile::testing::cli
