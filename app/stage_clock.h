// Wall time per stage of `track`'s loop (TrackSummary::stages): a scope adds its
// duration to one counter. steady_clock, two reads a scope: far below a frame's cost.
#pragma once

#include <chrono>

namespace facsimile::app {

class StageClock {
 public:
  explicit StageClock(double& milliseconds) : total_(milliseconds), start_(std::chrono::steady_clock::now()) {}
  ~StageClock() { total_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count(); }
  StageClock(const StageClock&) = delete;
  StageClock& operator=(const StageClock&) = delete;

 private:
  double& total_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace facsimile::app
