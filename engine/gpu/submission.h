// Submission — one reusable primary command buffer and the fence that says it is
// done: record with begin(), hand it to stages that only record, then submitAndWait().
// Timestamps — GPU timestamps around recorded work, for per-stage benchmark numbers.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <vector>

#include "gpu/handles.h"

namespace facsimile::gpu {

class Context;

class Submission {
 public:
  explicit Submission(const Context& context);
  ~Submission();
  Submission(const Submission&) = delete;
  Submission& operator=(const Submission&) = delete;

  // Waits for the last submission, then starts recording again.
  VkCommandBuffer begin();
  void submitAndWait();
  // The same in two halves: the device works on the commands from submit() on, and
  // the caller with it until wait() (which returns at once when nothing is in flight).
  void submit();
  void wait();
  [[nodiscard]] bool inFlight() const { return inFlight_; }

 private:
  const Context* context_;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  Fence fence_;
  bool inFlight_ = false;
};

class Timestamps {
 public:
  // Room for `capacity` marks; throws if the queue cannot write timestamps.
  Timestamps(const Context& context, uint32_t capacity);

  [[nodiscard]] static bool supported(const Context& context);
  void reset(VkCommandBuffer cmd);
  // Writes mark `index` once all earlier work has finished.
  void mark(VkCommandBuffer cmd, uint32_t index);
  // Milliseconds between consecutive marks 0..count-1 (after the submission completed).
  [[nodiscard]] std::vector<double> intervalsMs(uint32_t count) const;

 private:
  const Context* context_;
  uint32_t capacity_;
  QueryPool pool_;
};

}  // namespace facsimile::gpu
