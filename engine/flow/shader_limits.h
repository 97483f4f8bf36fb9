// The flow shaders' compile-time limits and push-constant layouts, seen from C++.
#pragma once

#include "compute/flow_shared.h"

namespace facsimile::flow::shader {
// The push-constant blocks must stay within the 128 bytes Vulkan guarantees.
static_assert(sizeof(BandpassPush) <= 128 && sizeof(CorrelatePush) <= 128 && sizeof(PropagatePush) <= 128);
}  // namespace facsimile::flow::shader
