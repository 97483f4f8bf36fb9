// The one check of a compute(requests) call's FlowRequest, for both backends
// (flow/gpu.h's GpuFlow and flow/cpu_flow.h's CpuFlow keep their frames in slots of
// their own kinds, each with `loaded`, `frameWidth`, `frameHeight` and `roi`).
#pragma once

#include <span>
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

// The flow a backend keeps between compute() calls (FlowRequest::keep): from which
// slot to which; none when from < 0.
struct KeptFlow {
  int from = -1, to = -1;
  // A slot loaded again: a kept flow from or to it no longer holds.
  void dropSlot(int slot) {
    if (from == slot || to == slot) *this = {};
  }
};

// Throws Error unless at most one request keeps its flow and every chained request
// (via >= 0) has the kept flow via → from and an earlier request via → to in this
// call. Returns, for each request, the index of the request it chains on, or -1.
inline std::vector<int> checkChains(std::span<const FlowRequest> requests, const KeptFlow& kept) {
  std::vector<int> chainedOn(requests.size(), -1);
  int keeping = 0;
  for (size_t i = 0; i < requests.size(); ++i) {
    const FlowRequest& r = requests[i];
    keeping += r.keep ? 1 : 0;
    if (r.via < 0) continue;
    const std::string name =
        "flow request from slot " + std::to_string(r.from) + " via slot " + std::to_string(r.via) + ": ";
    if (kept.from != r.via || kept.to != r.from)
      throw Error(name + "the last compute kept no flow from slot " + std::to_string(r.via) + " to slot " +
                  std::to_string(r.from));
    for (size_t j = 0; j < i && chainedOn[i] < 0; ++j)
      if (requests[j].from == r.via && requests[j].to == r.to) chainedOn[i] = static_cast<int>(j);
    if (chainedOn[i] < 0)
      throw Error(name + "no earlier request from slot " + std::to_string(r.via) + " to slot " + std::to_string(r.to));
  }
  if (keeping > 1) throw Error("flow requests: " + std::to_string(keeping) + " keep their flow, at most one may");
  return chainedOn;
}

}  // namespace facsimile::flow
