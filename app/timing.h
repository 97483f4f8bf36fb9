// Wall-clock timing for the commands that report milliseconds (flowcmp, bench).
#pragma once

#include <algorithm>
#include <chrono>
#include <vector>

namespace facsimile::app {

// Milliseconds one call of `f` takes.
template <typename F>
double elapsedMs(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// The median (upper median for an even count) of a non-empty set of timings.
inline double median(std::vector<double> values) {
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

// The median of `repeat` timings of `f`, ms.
template <typename F>
double medianMs(int repeat, F&& f) {
  std::vector<double> ms;
  for (int i = 0; i < repeat; ++i) ms.push_back(elapsedMs(f));
  return median(std::move(ms));
}

}  // namespace facsimile::app
