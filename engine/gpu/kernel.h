// Kernel — one compute shader with its pipeline. It only records: binding buffers by
// push descriptor, push constants and a dispatch sized from a thread count (the group
// count is derived from the shader's workgroup size). No allocation, no submit.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "gpu/handles.h"

namespace facsimile::gpu {

class Buffer;
class Context;

struct WorkgroupSize {
  uint32_t x = 1, y = 1, z = 1;
};

class Kernel {
 public:
  static constexpr uint32_t kMaxBuffers = 8;

  // `bufferCount` storage buffers at bindings 0..n-1 of set 0, `pushSize` bytes of
  // push constants; `groupSize` must equal the shader's local_size. `specialization`
  // sets int constants constant_id = 0, 1, … (loop bounds the compiler can unroll).
  Kernel(const Context& context, std::string_view shader, uint32_t bufferCount, uint32_t pushSize,
         WorkgroupSize groupSize, std::vector<int32_t> specialization = {});

  // Records a dispatch covering at least `threadsX` × `threadsY` invocations.
  void dispatch(VkCommandBuffer cmd, std::initializer_list<const Buffer*> buffers, const void* push,
                uint32_t threadsX, uint32_t threadsY, uint32_t threadsZ = 1) const;

  template <typename Push>
  void dispatch(VkCommandBuffer cmd, std::initializer_list<const Buffer*> buffers, const Push& push,
                uint32_t threadsX, uint32_t threadsY, uint32_t threadsZ = 1) const {
    static_assert(sizeof(Push) % 4 == 0);
    checkPushSize(sizeof(Push));
    dispatch(cmd, buffers, static_cast<const void*>(&push), threadsX, threadsY, threadsZ);
  }

  [[nodiscard]] const std::string& name() const { return name_; }

 private:
  void checkPushSize(size_t bytes) const;

  const Context* context_;
  std::string name_;
  uint32_t bufferCount_;
  uint32_t pushSize_;
  WorkgroupSize groupSize_;
  DescriptorSetLayout setLayout_;
  PipelineLayout layout_;
  Pipeline pipeline_;
};

// A global memory barrier between compute dispatches (writes visible to later reads).
void computeBarrier(VkCommandBuffer cmd);
// Transfer writes → compute reads, and compute writes → transfer reads.
void transferToComputeBarrier(VkCommandBuffer cmd);
void computeToTransferBarrier(VkCommandBuffer cmd);
// Transfer writes → host reads, before the fence the host waits on.
void transferToHostBarrier(VkCommandBuffer cmd);

}  // namespace facsimile::gpu
