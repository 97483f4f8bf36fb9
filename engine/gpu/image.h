// Image — a 2D VkImage with its own device memory and one view: colour and depth
// attachments of the graphics pass and the textures it samples. Format support is
// checked when the image is made, so an unsupported format is an Error naming it,
// not a validation message.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>

#include "gpu/handles.h"

namespace facsimile::gpu {

class Context;

struct ImageDesc {
  uint32_t width = 0;
  uint32_t height = 0;
  VkFormat format = VK_FORMAT_R8G8B8A8_UNORM;
  VkImageUsageFlags usage = 0;
  VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT;
};

class Image {
 public:
  Image() = default;
  Image(const Context& context, const ImageDesc& desc, const char* name);
  Image(Image&&) noexcept = default;
  // Releases this image's handles in destruction order before taking the other's.
  Image& operator=(Image&& other) noexcept;

  [[nodiscard]] VkImage handle() const { return image_.get(); }
  [[nodiscard]] VkImageView view() const { return view_.get(); }
  [[nodiscard]] const ImageDesc& desc() const { return desc_; }
  [[nodiscard]] uint32_t width() const { return desc_.width; }
  [[nodiscard]] uint32_t height() const { return desc_.height; }
  [[nodiscard]] explicit operator bool() const { return static_cast<bool>(image_); }

 private:
  ImageDesc desc_;
  // Destruction order (last declared first): view, image, then its memory.
  DeviceMemory memory_;
  ImageHandle image_;
  ImageView view_;
};

// The format features `format` has with optimal tiling.
VkFormatFeatureFlags optimalFeatures(const Context& context, VkFormat format);

// The first depth format usable as an optimal-tiling depth attachment, preferring
// 32-bit float; throws if the device has none (the spec guarantees D32 or X8_D24).
VkFormat chooseDepthFormat(const Context& context);

// One image layout transition with the stages and accesses on either side.
void imageBarrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from, VkImageLayout to,
                  VkPipelineStageFlags srcStage, VkAccessFlags srcAccess, VkPipelineStageFlags dstStage,
                  VkAccessFlags dstAccess);

// A sampler for textures: bilinear, clamped to the edge, no mipmaps.
Sampler makeLinearSampler(const Context& context, const char* name);

}  // namespace facsimile::gpu
