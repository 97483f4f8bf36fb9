// Swapchain — a VkSwapchainKHR on a window's surface with its images, made for one
// size; the presenter makes a new one (handing over the old) when the window resizes
// or the surface says the old one is out of date.
//
// Its images are written by a copy (the presenter blits the renderer's frame into
// them), so they need TRANSFER_DST; TRANSFER_SRC as well where the surface allows,
// so a screenshot can read back exactly what the window was given.
#pragma once

#include <vulkan/vulkan.h>

#include <vector>

#include "gpu/handles.h"

namespace facsimile::gpu {
class Context;
}

namespace facsimile::render {

class Swapchain {
 public:
  // `wanted` is the window's framebuffer size (used where the surface leaves it open).
  Swapchain(const gpu::Context& context, VkSurfaceKHR surface, VkExtent2D wanted, VkSwapchainKHR old = VK_NULL_HANDLE);

  [[nodiscard]] VkSwapchainKHR handle() const { return swapchain_.get(); }
  [[nodiscard]] VkFormat format() const { return format_; }
  [[nodiscard]] VkExtent2D extent() const { return extent_; }
  [[nodiscard]] const std::vector<VkImage>& images() const { return images_; }
  // TRANSFER_SRC is among the images' usages (screenshots copy from them).
  [[nodiscard]] bool readable() const { return readable_; }

 private:
  VkFormat format_ = VK_FORMAT_UNDEFINED;
  VkExtent2D extent_{};
  bool readable_ = false;
  gpu::Swapchain swapchain_;
  std::vector<VkImage> images_;  // owned by the swapchain
};

}  // namespace facsimile::render
