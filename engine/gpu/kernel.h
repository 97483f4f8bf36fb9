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

// How a shader reads one binding: a storage buffer (read and written), or, for
// inputs, a uniform texel buffer of 32-bit float texels (R32, R32G32 or
// R32G32B32A32) viewing the whole buffer. lavapipe (Mesa 22) loads a storage buffer
// lane by lane, in a loop with branches and a bounds test per lane and component,
// but fetches texels with straight-line gathers: on the 2-core development machine a
// vec2 read cost 1.06 ns a lane from a storage buffer and 0.35 from a texel buffer,
// and stage 2 ran 40% faster for it. A real GPU reads either at full speed.
struct Binding {
  VkDescriptorType type = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  VkFormat format = VK_FORMAT_UNDEFINED;  // texels only
  static constexpr Binding storage() { return {}; }
  static constexpr Binding texels(VkFormat format) { return {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, format}; }
};

class Kernel {
 public:
  static constexpr uint32_t kMaxBuffers = 8;

  // One buffer at each of bindings 0..n-1 of set 0, read as `bindings` says;
  // `pushSize` bytes of push constants; `groupSize` must equal the shader's
  // local_size. `specialization` sets int constants constant_id = 0, 1, … (loop
  // bounds the compiler can unroll). Throws Error for a texel format the device
  // cannot read from a uniform texel buffer.
  Kernel(const Context& context, std::string_view shader, std::vector<Binding> bindings, uint32_t pushSize,
         WorkgroupSize groupSize, std::vector<int32_t> specialization = {});
  // `bufferCount` storage buffers.
  Kernel(const Context& context, std::string_view shader, uint32_t bufferCount, uint32_t pushSize,
         WorkgroupSize groupSize, std::vector<int32_t> specialization = {});

  // Records a dispatch covering at least `threadsX` × `threadsY` invocations. A
  // texel binding's buffer must allow texel views (Buffer::texelView) and hold no
  // more texels than the device's maxTexelBufferElements (Error otherwise).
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
  std::vector<Binding> bindings_;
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
