#include "flow/strip_layout.h"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <thread>
#include <tuple>
#include <vector>

namespace facsimile::flow::gpu {

namespace {

int ceilDiv(int a, int b) { return (a + b - 1) / b; }

// Strips of `rows` rows (the last of what is left) over `height`, `columns` blocks
// across, into a dispatch within the device's limit.
StripDispatch layout(int columns, int height, int rows, uint32_t maxGroupsX) {
  StripDispatch d;
  d.layout = {columns, ceilDiv(height, rows), rows};
  const uint64_t invocations = static_cast<uint64_t>(columns) * static_cast<uint64_t>(d.layout.strips);
  const uint64_t widest = static_cast<uint64_t>(maxGroupsX) * shader::kStripGroup;
  d.threadsX = static_cast<uint32_t>(std::min(invocations, widest));
  d.threadsY = static_cast<uint32_t>((invocations + d.threadsX - 1) / d.threadsX);
  return d;
}

// Rows a strip of `s` strips has, rounded up to the multiple.
int stripRows(int height, int strips, int multiple) { return ceilDiv(ceilDiv(height, strips), multiple) * multiple; }

}  // namespace

double busiestThreadRows(const StripDispatch& d, int height, const HostSplit& split) {
  const shader::StripLayout& s = d.layout;
  const int blocks = s.columns * s.strips;
  const int lanes = static_cast<int>(shader::kStripGroup);
  const int groups = ceilDiv(blocks, lanes);
  // A workgroup's lanes run in lockstep: its cost is its tallest strip's rows. Blocks
  // run strip by strip (flow_strip.glsl), so that is its first block's strip unless
  // that is the last strip, which is never taller.
  std::vector<double> cost(static_cast<size_t>(groups));
  for (int g = 0; g < groups; ++g) {
    const int strip = (g * lanes) / s.columns;
    const int rows = std::min(s.rows, height - strip * s.rows);
    cost[static_cast<size_t>(g)] = rows + split.leadRows;
  }
  const int threads = std::max(split.threads, 1);
  std::vector<double> load(static_cast<size_t>(threads), 0.0);
  const int run = groups / threads;
  for (int t = 0; t < threads; ++t)
    for (int g = t * run; g < (t + 1) * run; ++g) load[static_cast<size_t>(t)] += cost[static_cast<size_t>(g)];
  // The remainder one at a time, each to the thread that frees up first.
  for (int g = threads * run; g < groups; ++g) *std::min_element(load.begin(), load.end()) += cost[static_cast<size_t>(g)];
  return *std::max_element(load.begin(), load.end());
}

StripDispatch planStrips(int width, int height, int block, int maxRows, int minRows, uint32_t maxGroupsX,
                         int rowMultiple, const HostSplit& split) {
  const int columns = ceilDiv(width, block);
  const int multiple = std::max(rowMultiple, 1);
  // No fewer strips than maxRows allows and no more than minRows allows (but never
  // fewer than the first).
  const int fewest = ceilDiv(height, maxRows);
  const int most = std::max(fewest, height / std::max(minRows, 1));
  if (split.threads <= 1) {
    const int strips = std::clamp(ceilDiv(kStripTarget, columns), fewest, most);
    return layout(columns, height, stripRows(height, strips, multiple), maxGroupsX);
  }
  StripDispatch best;
  std::tuple<double, double, int> bestKey{0.0, 0.0, 0};
  for (int strips = fewest; strips <= most; ++strips) {
    const StripDispatch d = layout(columns, height, stripRows(height, strips, multiple), maxGroupsX);
    const double all = static_cast<double>(d.layout.strips) * (d.layout.rows + split.leadRows);
    const std::tuple<double, double, int> key{busiestThreadRows(d, height, split), all, d.layout.strips};
    if (strips == fewest || key < bestKey) {
      best = d;
      bestKey = key;
    }
  }
  return best;
}

int lavapipeThreads() {
  // As llvmpipe counts them: one a core unless LP_NUM_THREADS says (0: none, the
  // dispatch runs on the submitting thread), at most LP_MAX_THREADS (16).
  constexpr int kMax = 16;
  if (const char* given = std::getenv("LP_NUM_THREADS")) {
    int n = 0;
    const char* end = given + std::strlen(given);
    if (std::from_chars(given, end, n).ptr == end) return std::clamp(n, 0, kMax);
  }
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  return cores > 1 ? std::min(cores, kMax) : 0;
}

}  // namespace facsimile::flow::gpu
