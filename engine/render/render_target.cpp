#include "render/render_target.h"

#include <algorithm>
#include <string>

#include "core/error.h"
#include "gpu/check.h"
#include "gpu/context.h"
#include "gpu/kernel.h"
#include "render/face_pipelines.h"

namespace facsimile::render {

void checkRenderSize(const gpu::Context& context, int width, int height) {
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  if (width < 1 || height < 1) throw InputError("render size " + size + ": width and height must be at least 1");
  const VkPhysicalDeviceLimits& limits = context.limits();
  const auto within = [&](int value, uint32_t limit, const char* name) {
    if (static_cast<uint32_t>(value) > limit)
      throw InputError("render size " + size + ": beyond the device's limit of " + std::to_string(limit) + " (" + name +
                       " of '" + context.info().name + "')");
  };
  within(width, limits.maxImageDimension2D, "maxImageDimension2D");
  within(height, limits.maxImageDimension2D, "maxImageDimension2D");
  within(width, limits.maxFramebufferWidth, "maxFramebufferWidth");
  within(height, limits.maxFramebufferHeight, "maxFramebufferHeight");
  const uint64_t pixels = static_cast<uint64_t>(width) * static_cast<uint64_t>(height);
  if (pixels > kMaxRenderPixels)
    throw InputError("render size " + size + ": " + std::to_string(pixels) + " pixels, more than the limit of " +
                     std::to_string(kMaxRenderPixels));
}

RenderTarget::RenderTarget(const gpu::Context& context, VkRenderPass pass, VkFormat depthFormat, int width, int height)
    : width_(width), height_(height) {
  checkRenderSize(context, width, height);
  const auto w = static_cast<uint32_t>(width), h = static_cast<uint32_t>(height);
  colour_ =
      gpu::Image(context,
                 {w, h, FacePipelines::kColourFormat,
                  VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, VK_IMAGE_ASPECT_COLOR_BIT},
                 "face colour");
  depth_ =
      gpu::Image(context, {w, h, depthFormat, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, VK_IMAGE_ASPECT_DEPTH_BIT},
                 "face depth");

  const VkImageView views[] = {colour_.view(), depth_.view()};
  VkFramebufferCreateInfo info{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
  info.renderPass = pass;
  info.attachmentCount = 2;
  info.pAttachments = views;
  info.width = w;
  info.height = h;
  info.layers = 1;
  VkFramebuffer framebuffer = VK_NULL_HANDLE;
  FACSIMILE_VK_CHECK(vkCreateFramebuffer(context.device(), &info, nullptr, &framebuffer));
  framebuffer_ = gpu::Framebuffer(context.device(), framebuffer);

  readback_ = gpu::Buffer(context, static_cast<VkDeviceSize>(w) * h * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                          gpu::MemoryUse::Readback, "face readback");
}

void RenderTarget::recordReadback(VkCommandBuffer cmd) const {
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {static_cast<uint32_t>(width_), static_cast<uint32_t>(height_), 1};
  vkCmdCopyImageToBuffer(cmd, colour_.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback_.handle(), 1, &region);
  gpu::transferToHostBarrier(cmd);
}

}  // namespace facsimile::render
