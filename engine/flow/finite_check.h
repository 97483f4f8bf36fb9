// The one check every flow passes where a backend produces it: no NaN or Inf leaves
// the flow stages unnoticed (a warp by a NaN flow reads nothing the image has, and a
// tracker fitted to it fits nothing).
#pragma once

#include <string_view>

#include "flow/types.h"

namespace facsimile::flow {

// Throws Error naming `backend` ("CPU", "GPU") and how many vectors (flow or
// covariance) are not finite, unless every value of `field` is finite.
void checkFinite(const FlowField& field, std::string_view backend);

}  // namespace facsimile::flow
