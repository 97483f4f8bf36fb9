#include "render/swapchain.h"

#include <algorithm>
#include <string>

#include "core/error.h"
#include "gpu/check.h"
#include "gpu/context.h"

namespace facsimile::render {

namespace {

// UNORM first: the renderer's colours are the values to show (no linear-light
// pipeline), the same bytes a headless render writes to PNG.
VkSurfaceFormatKHR chooseFormat(const std::vector<VkSurfaceFormatKHR>& formats) {
  for (VkFormat wanted : {VK_FORMAT_B8G8R8A8_UNORM, VK_FORMAT_R8G8B8A8_UNORM})
    for (const VkSurfaceFormatKHR& f : formats)
      if (f.format == wanted && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) return f;
  return formats.front();
}

}  // namespace

Swapchain::Swapchain(const gpu::Context& context, VkSurfaceKHR surface, VkExtent2D wanted, VkSwapchainKHR old) {
  const VkPhysicalDevice physical = context.physicalDevice();
  VkSurfaceCapabilitiesKHR caps;
  FACSIMILE_VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(physical, surface, &caps));

  uint32_t count = 0;
  FACSIMILE_VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(physical, surface, &count, nullptr));
  std::vector<VkSurfaceFormatKHR> formats(count);
  FACSIMILE_VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(physical, surface, &count, formats.data()));
  if (formats.empty()) throw Error("the window's surface offers no image format");
  const VkSurfaceFormatKHR format = chooseFormat(formats);
  format_ = format.format;

  if (!(caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_DST_BIT))
    throw Error("the window's swapchain images cannot be copied into (no TRANSFER_DST usage)");
  readable_ = caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT;

  if (caps.currentExtent.width != UINT32_MAX) {
    extent_ = caps.currentExtent;
  } else {
    extent_.width = std::clamp(wanted.width, caps.minImageExtent.width, caps.maxImageExtent.width);
    extent_.height = std::clamp(wanted.height, caps.minImageExtent.height, caps.maxImageExtent.height);
  }

  uint32_t images = caps.minImageCount + 1;
  if (caps.maxImageCount > 0) images = std::min(images, caps.maxImageCount);
  VkCompositeAlphaFlagBitsKHR alpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
  if (!(caps.supportedCompositeAlpha & alpha))
    for (VkCompositeAlphaFlagBitsKHR a : {VK_COMPOSITE_ALPHA_INHERIT_BIT_KHR, VK_COMPOSITE_ALPHA_PRE_MULTIPLIED_BIT_KHR,
                                          VK_COMPOSITE_ALPHA_POST_MULTIPLIED_BIT_KHR})
      if (caps.supportedCompositeAlpha & a) {
        alpha = a;
        break;
      }

  VkSwapchainCreateInfoKHR info{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
  info.surface = surface;
  info.minImageCount = images;
  info.imageFormat = format.format;
  info.imageColorSpace = format.colorSpace;
  info.imageExtent = extent_;
  info.imageArrayLayers = 1;
  info.imageUsage = VK_IMAGE_USAGE_TRANSFER_DST_BIT | (readable_ ? VK_IMAGE_USAGE_TRANSFER_SRC_BIT : 0);
  info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.preTransform = caps.currentTransform;
  info.compositeAlpha = alpha;
  info.presentMode = VK_PRESENT_MODE_FIFO_KHR;  // always there; paces the viewer to the display
  info.clipped = VK_TRUE;
  info.oldSwapchain = old;
  VkSwapchainKHR swapchain = VK_NULL_HANDLE;
  FACSIMILE_VK_CHECK(vkCreateSwapchainKHR(context.device(), &info, nullptr, &swapchain));
  swapchain_ = gpu::Swapchain(context.device(), swapchain);

  FACSIMILE_VK_CHECK(vkGetSwapchainImagesKHR(context.device(), swapchain, &count, nullptr));
  images_.resize(count);
  FACSIMILE_VK_CHECK(vkGetSwapchainImagesKHR(context.device(), swapchain, &count, images_.data()));
}

}  // namespace facsimile::render
