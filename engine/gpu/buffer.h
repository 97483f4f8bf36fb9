// Buffer — a VkBuffer with its own memory. Storage buffers hold every flow quantity;
// host-visible ones stage uploads and readbacks (the headless recipe: copy, barrier,
// fence, invalidate), so the same code is right on lavapipe and on a discrete GPU.
#pragma once

#include <vulkan/vulkan.h>

#include <array>
#include <cstddef>

#include "gpu/handles.h"

namespace facsimile::gpu {

class Context;

enum class MemoryUse {
  Device,    // device-local, written and read by shaders
  Upload,    // host-visible, written by the CPU, copied from
  Readback,  // host-visible (cached where possible), copied into, read by the CPU
};

class Buffer {
 public:
  Buffer() = default;
  Buffer(const Context& context, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUse use, const char* name);
  ~Buffer();
  Buffer(Buffer&& other) noexcept;
  Buffer& operator=(Buffer&& other) noexcept;

  [[nodiscard]] VkBuffer handle() const { return buffer_.get(); }
  [[nodiscard]] VkDeviceSize size() const { return size_; }
  // A view of the whole buffer as texels of `format` (R32, R32G32 or R32G32B32A32
  // float), for a shader that reads it as a uniform texel buffer (gpu/kernel.h's
  // Binding::texels); made on first use and kept as long as the buffer. Throws Error
  // for a buffer made without VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT.
  [[nodiscard]] VkBufferView texelView(VkFormat format) const;
  [[nodiscard]] explicit operator bool() const { return static_cast<bool>(buffer_); }

  // Host-visible buffers only: persistently mapped memory.
  [[nodiscard]] void* mapped() const { return mapped_; }
  void write(const void* data, size_t bytes, size_t offset = 0);
  void read(void* data, size_t bytes, size_t offset = 0) const;  // invalidates first if non-coherent

 private:
  void release();  // unmap, then destroy the buffer before freeing its memory

  VkDevice device_ = VK_NULL_HANDLE;
  VkDeviceSize size_ = 0;
  VkBufferUsageFlags usage_ = 0;
  bool coherent_ = true;
  // Destruction order (members are destroyed last first): views, buffer, memory.
  DeviceMemory memory_;
  BufferHandle buffer_;
  struct View {
    VkFormat format = VK_FORMAT_UNDEFINED;
    BufferView view;
  };
  mutable std::array<View, 3> views_;  // one per texel format asked for
  void* mapped_ = nullptr;
};

}  // namespace facsimile::gpu
