#include "gpu/buffer.h"

#include <cstring>
#include <string>
#include <utility>

#include "gpu/check.h"
#include "gpu/context.h"

namespace facsimile::gpu {

Buffer::Buffer(const Context& context, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUse use, const char* name)
    : device_(context.device()), size_(size), usage_(usage) {
  if (size == 0) throw Error(std::string("buffer '") + name + "' of size 0");
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = size;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VkBuffer buffer = VK_NULL_HANDLE;
  FACSIMILE_VK_CHECK(vkCreateBuffer(device_, &info, nullptr, &buffer));
  buffer_ = BufferHandle(device_, buffer);
  context.setName(reinterpret_cast<uint64_t>(buffer), VK_OBJECT_TYPE_BUFFER, name);

  VkMemoryRequirements requirements;
  vkGetBufferMemoryRequirements(device_, buffer, &requirements);

  uint32_t type = 0;
  switch (use) {
    case MemoryUse::Device:
      type = context.findMemoryType(requirements.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
      break;
    case MemoryUse::Upload:
      type = context.findMemoryType(requirements.memoryTypeBits,
                                    VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
      break;
    case MemoryUse::Readback: {
      const VkMemoryPropertyFlags cached = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
      const bool haveCached = context.hasMemoryType(requirements.memoryTypeBits, cached);
      type = context.findMemoryType(requirements.memoryTypeBits,
                                    haveCached ? cached : VkMemoryPropertyFlags{VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT});
      break;
    }
  }

  VkMemoryAllocateInfo allocate{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  allocate.allocationSize = requirements.size;
  allocate.memoryTypeIndex = type;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  const VkResult result = vkAllocateMemory(device_, &allocate, nullptr, &memory);
  if (result == VK_ERROR_OUT_OF_DEVICE_MEMORY || result == VK_ERROR_OUT_OF_HOST_MEMORY)
    throw Error(std::string("out of memory allocating buffer '") + name + "' (" + std::to_string(size) + " bytes)");
  FACSIMILE_VK_CHECK(result);
  memory_ = DeviceMemory(device_, memory);
  FACSIMILE_VK_CHECK(vkBindBufferMemory(device_, buffer, memory, 0));

  if (use != MemoryUse::Device) {
    VkPhysicalDeviceMemoryProperties properties;
    vkGetPhysicalDeviceMemoryProperties(context.physicalDevice(), &properties);
    coherent_ = properties.memoryTypes[type].propertyFlags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    FACSIMILE_VK_CHECK(vkMapMemory(device_, memory, 0, VK_WHOLE_SIZE, 0, &mapped_));
  }
}

Buffer::~Buffer() { release(); }

Buffer::Buffer(Buffer&& other) noexcept
    : device_(other.device_),
      size_(std::exchange(other.size_, 0)),
      usage_(other.usage_),
      coherent_(other.coherent_),
      memory_(std::move(other.memory_)),
      buffer_(std::move(other.buffer_)),
      views_(std::move(other.views_)),
      mapped_(std::exchange(other.mapped_, nullptr)) {}

Buffer& Buffer::operator=(Buffer&& other) noexcept {
  if (this != &other) {
    release();
    device_ = other.device_;
    size_ = std::exchange(other.size_, 0);
    usage_ = other.usage_;
    coherent_ = other.coherent_;
    memory_ = std::move(other.memory_);
    buffer_ = std::move(other.buffer_);
    views_ = std::move(other.views_);
    mapped_ = std::exchange(other.mapped_, nullptr);
  }
  return *this;
}

void Buffer::release() {
  if (mapped_ && memory_) vkUnmapMemory(device_, memory_.get());
  mapped_ = nullptr;
  for (View& v : views_) v = View{};
  buffer_.reset();
  memory_.reset();
  size_ = 0;
}

VkBufferView Buffer::texelView(VkFormat format) const {
  if (!buffer_) throw Error("texel view of an empty buffer");
  if (!(usage_ & VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT))
    throw Error("texel view of a buffer made without VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT");
  for (const View& v : views_)
    if (v.view && v.format == format) return v.view.get();
  for (View& v : views_) {
    if (v.view) continue;
    VkBufferViewCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
    info.buffer = buffer_.get();
    info.format = format;
    info.offset = 0;
    info.range = VK_WHOLE_SIZE;
    VkBufferView view = VK_NULL_HANDLE;
    FACSIMILE_VK_CHECK(vkCreateBufferView(device_, &info, nullptr, &view));
    v = View{format, BufferView(device_, view)};
    return view;
  }
  throw Error("texel views of " + std::to_string(views_.size()) + " formats of one buffer, the most it keeps");
}

void Buffer::write(const void* data, size_t bytes, size_t offset) {
  if (!mapped_) throw Error("write to a buffer that is not host-visible");
  if (offset + bytes > size_) throw Error("write past the end of a buffer");
  std::memcpy(static_cast<char*>(mapped_) + offset, data, bytes);
}

void Buffer::read(void* data, size_t bytes, size_t offset) const {
  if (!mapped_) throw Error("read from a buffer that is not host-visible");
  if (offset + bytes > size_) throw Error("read past the end of a buffer");
  if (!coherent_) {
    VkMappedMemoryRange range{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE};
    range.memory = memory_.get();
    range.offset = 0;
    range.size = VK_WHOLE_SIZE;
    FACSIMILE_VK_CHECK(vkInvalidateMappedMemoryRanges(device_, 1, &range));
  }
  std::memcpy(data, static_cast<const char*>(mapped_) + offset, bytes);
}

}  // namespace facsimile::gpu
