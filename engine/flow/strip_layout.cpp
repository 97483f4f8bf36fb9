#include "flow/strip_layout.h"

#include <algorithm>

namespace facsimile::flow::gpu {

namespace {
int ceilDiv(int a, int b) { return (a + b - 1) / b; }
}  // namespace

StripDispatch planStrips(int width, int height, int block, int maxRows, int minRows, uint32_t maxGroupsX,
                         int rowMultiple) {
  StripDispatch d;
  const int columns = ceilDiv(width, block);
  // As many strips as the target asks, no fewer than maxRows allows and no more than
  // minRows allows (but never fewer than the first).
  const int fewest = ceilDiv(height, maxRows);
  const int most = std::max(fewest, height / std::max(minRows, 1));
  const int strips = std::clamp(ceilDiv(kStripTarget, columns), fewest, most);
  // Even strips: rows a strip (rounded up to the multiple), then the strips those
  // rows need.
  const int multiple = std::max(rowMultiple, 1);
  const int rows = ceilDiv(ceilDiv(height, strips), multiple) * multiple;
  d.layout = {columns, ceilDiv(height, rows), rows};
  const uint64_t invocations = static_cast<uint64_t>(columns) * static_cast<uint64_t>(d.layout.strips);
  const uint64_t widest = static_cast<uint64_t>(maxGroupsX) * shader::kStripGroup;
  d.threadsX = static_cast<uint32_t>(std::min(invocations, widest));
  d.threadsY = static_cast<uint32_t>((invocations + d.threadsX - 1) / d.threadsX);
  return d;
}

}  // namespace facsimile::flow::gpu
