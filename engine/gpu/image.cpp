#include "gpu/image.h"

#include <string>
#include <utility>

#include "gpu/check.h"
#include "gpu/context.h"

namespace facsimile::gpu {

namespace {

// The features an image with these usages needs from its format.
VkFormatFeatureFlags neededFeatures(VkImageUsageFlags usage) {
  VkFormatFeatureFlags features = 0;
  if (usage & VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT) features |= VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BIT;
  if (usage & VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT) features |= VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT;
  if (usage & VK_IMAGE_USAGE_SAMPLED_BIT) features |= VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT;
  if (usage & VK_IMAGE_USAGE_TRANSFER_SRC_BIT) features |= VK_FORMAT_FEATURE_TRANSFER_SRC_BIT;
  if (usage & VK_IMAGE_USAGE_TRANSFER_DST_BIT) features |= VK_FORMAT_FEATURE_TRANSFER_DST_BIT;
  return features;
}

}  // namespace

VkFormatFeatureFlags optimalFeatures(const Context& context, VkFormat format) {
  VkFormatProperties properties;
  vkGetPhysicalDeviceFormatProperties(context.physicalDevice(), format, &properties);
  return properties.optimalTilingFeatures;
}

VkFormat chooseDepthFormat(const Context& context) {
  for (VkFormat format :
       {VK_FORMAT_D32_SFLOAT, VK_FORMAT_X8_D24_UNORM_PACK32, VK_FORMAT_D24_UNORM_S8_UINT, VK_FORMAT_D32_SFLOAT_S8_UINT})
    if (optimalFeatures(context, format) & VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT) return format;
  throw Error("device '" + context.info().name + "' has no depth attachment format (D32, D24)");
}

Image::Image(const Context& context, const ImageDesc& desc, const char* name) : desc_(desc) {
  const VkDevice device = context.device();
  const VkFormatFeatureFlags needed = neededFeatures(desc.usage);
  if ((optimalFeatures(context, desc.format) & needed) != needed)
    throw Error(std::string("image '") + name + "': format " + std::to_string(desc.format) +
                " lacks the features its usage needs on device '" + context.info().name + "'");

  VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  info.imageType = VK_IMAGE_TYPE_2D;
  info.format = desc.format;
  info.extent = {desc.width, desc.height, 1};
  info.mipLevels = 1;
  info.arrayLayers = 1;
  info.samples = VK_SAMPLE_COUNT_1_BIT;
  info.tiling = VK_IMAGE_TILING_OPTIMAL;
  info.usage = desc.usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkImage image = VK_NULL_HANDLE;
  FACSIMILE_VK_CHECK(vkCreateImage(device, &info, nullptr, &image));
  image_ = ImageHandle(device, image);
  context.setName(reinterpret_cast<uint64_t>(image), VK_OBJECT_TYPE_IMAGE, name);

  VkMemoryRequirements requirements;
  vkGetImageMemoryRequirements(device, image, &requirements);
  VkMemoryAllocateInfo allocate{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  allocate.allocationSize = requirements.size;
  allocate.memoryTypeIndex = context.findMemoryType(requirements.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  VkDeviceMemory memory = VK_NULL_HANDLE;
  const VkResult result = vkAllocateMemory(device, &allocate, nullptr, &memory);
  if (result == VK_ERROR_OUT_OF_DEVICE_MEMORY || result == VK_ERROR_OUT_OF_HOST_MEMORY)
    throw Error(std::string("out of memory allocating image '") + name + "' (" + std::to_string(desc.width) + "x" +
                std::to_string(desc.height) + ")");
  FACSIMILE_VK_CHECK(result);
  memory_ = DeviceMemory(device, memory);
  FACSIMILE_VK_CHECK(vkBindImageMemory(device, image, memory, 0));

  VkImageViewCreateInfo viewInfo{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  viewInfo.image = image;
  viewInfo.viewType = VK_IMAGE_VIEW_TYPE_2D;
  viewInfo.format = desc.format;
  viewInfo.subresourceRange = {desc.aspect, 0, 1, 0, 1};
  VkImageView view = VK_NULL_HANDLE;
  FACSIMILE_VK_CHECK(vkCreateImageView(device, &viewInfo, nullptr, &view));
  view_ = ImageView(device, view);
}

Image& Image::operator=(Image&& other) noexcept {
  if (this != &other) {
    view_.reset();
    image_.reset();
    memory_.reset();
    desc_ = other.desc_;
    memory_ = std::move(other.memory_);
    image_ = std::move(other.image_);
    view_ = std::move(other.view_);
  }
  return *this;
}

void imageBarrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from, VkImageLayout to,
                  VkPipelineStageFlags srcStage, VkAccessFlags srcAccess, VkPipelineStageFlags dstStage,
                  VkAccessFlags dstAccess) {
  VkImageMemoryBarrier barrier{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  barrier.srcAccessMask = srcAccess;
  barrier.dstAccessMask = dstAccess;
  barrier.oldLayout = from;
  barrier.newLayout = to;
  barrier.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  barrier.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  barrier.image = image;
  barrier.subresourceRange = {aspect, 0, 1, 0, 1};
  vkCmdPipelineBarrier(cmd, srcStage, dstStage, 0, 0, nullptr, 0, nullptr, 1, &barrier);
}

Sampler makeLinearSampler(const Context& context, const char* name) {
  VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  info.magFilter = VK_FILTER_LINEAR;
  info.minFilter = VK_FILTER_LINEAR;
  info.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  info.addressModeU = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  info.addressModeV = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  info.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  info.maxLod = 0.0f;
  VkSampler sampler = VK_NULL_HANDLE;
  FACSIMILE_VK_CHECK(vkCreateSampler(context.device(), &info, nullptr, &sampler));
  context.setName(reinterpret_cast<uint64_t>(sampler), VK_OBJECT_TYPE_SAMPLER, name);
  return Sampler(context.device(), sampler);
}

}  // namespace facsimile::gpu
