// The one check of a compute(requests) call's FlowRequest, for both backends
// (flow/gpu.h's GpuFlow and flow/cpu_flow.h's CpuFlow keep their frames in slots of
// their own kinds, each with `loaded`, `frameWidth`, `frameHeight` and `roi`).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "flow/types.h"

namespace facsimile::flow {

// Throws Error (a caller's mistake, not the user's) unless `r` names two loaded
// slots holding frames of one size and region of interest, and has an output.
// Returns the two slots.
template <typename Slot>
std::pair<const Slot*, const Slot*> checkRequest(const FlowRequest& r, const std::vector<Slot>& slots) {
  auto loaded = [&](int index) -> const Slot& {
    if (index < 0 || index >= static_cast<int>(slots.size()) || !slots[index].loaded)
      throw Error("flow request from slot " + std::to_string(r.from) + " to slot " + std::to_string(r.to) + ": slot " +
                  std::to_string(index) + " holds no frame");
    return slots[index];
  };
  const Slot &a = loaded(r.from), &b = loaded(r.to);
  if (a.frameWidth != b.frameWidth || a.frameHeight != b.frameHeight || !(a.roi == b.roi))
    throw Error("flow request from slot " + std::to_string(r.from) + " to slot " + std::to_string(r.to) +
                ": the slots hold frames of different sizes or regions");
  if (!r.out) throw Error("flow request without an output field");
  return {&a, &b};
}

}  // namespace facsimile::flow
