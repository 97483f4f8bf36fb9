// The flow shaders' compile-time limits and push-constant layouts, seen from C++.
#pragma once

#include "compute/flow_shared.h"
