// Buffer — a VkBuffer with its own memory. Storage buffers hold every flow quantity;
// host-visible ones stage uploads and readbacks (the headless recipe: copy, barrier,
// fence, invalidate), so the same code is right on lavapipe and on a discrete GPU.
#pragma once

#include <vulkan/vulkan.h>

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
  [[nodiscard]] explicit operator bool() const { return static_cast<bool>(buffer_); }

  // Host-visible buffers only: persistently mapped memory.
  [[nodiscard]] void* mapped() const { return mapped_; }
  void write(const void* data, size_t bytes, size_t offset = 0);
  void read(void* data, size_t bytes, size_t offset = 0) const;  // invalidates first if non-coherent

 private:
  void release();  // unmap, then destroy the buffer before freeing its memory

  VkDevice device_ = VK_NULL_HANDLE;
  VkDeviceSize size_ = 0;
  bool coherent_ = true;
  // Destruction order (members are destroyed last first): buffer, then memory.
  DeviceMemory memory_;
  BufferHandle buffer_;
  void* mapped_ = nullptr;
};

}  // namespace facsimile::gpu
