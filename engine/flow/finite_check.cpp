#include "flow/finite_check.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace facsimile::flow {

namespace {

// Pixels of `image` with a channel that is not finite.
size_t notFinite(const ImageF& image) {
  size_t count = 0;
  const size_t channels = static_cast<size_t>(std::max(1, image.channels));
  for (size_t i = 0; i < image.data.size(); i += channels)
    if (!std::all_of(image.data.begin() + static_cast<std::ptrdiff_t>(i),
                     image.data.begin() + static_cast<std::ptrdiff_t>(i + channels),
                     [](float v) { return std::isfinite(v); }))
      ++count;
  return count;
}

}  // namespace

void checkFinite(const FlowField& field, std::string_view backend) {
  const size_t flow = notFinite(field.flow), covariance = notFinite(field.covariance);
  if (flow == 0 && covariance == 0) return;
  const size_t pixels = static_cast<size_t>(field.flow.width) * field.flow.height;
  throw Error("the " + std::string(backend) + " flow has " + std::to_string(std::max(flow, covariance)) + " of " +
              std::to_string(pixels) + " vectors that are not finite (" + std::to_string(flow) + " flow, " +
              std::to_string(covariance) +
              " covariance): the frames or the parameters (--set) drove the stages out of range");
}

}  // namespace facsimile::flow
