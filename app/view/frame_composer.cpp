#include "app/view/frame_composer.h"

#include <algorithm>

#include "app/view/imgui_layer.h"
#include "gpu/check.h"
#include "gpu/context.h"
#include "render/render_target.h"

namespace facsimile::app::view {

namespace {

// The part of a w x h panel placed at `at` that lies inside `extent`.
VkExtent3D clipped(Rect at, int w, int h, VkExtent2D extent) {
  const int width = std::min({w, at.width, static_cast<int>(extent.width) - at.x});
  const int height = std::min({h, at.height, static_cast<int>(extent.height) - at.y});
  if (at.x < 0 || at.y < 0 || width <= 0 || height <= 0) return {0, 0, 0};
  return {static_cast<uint32_t>(width), static_cast<uint32_t>(height), 1};
}

}  // namespace

FrameComposer::FrameComposer(const gpu::Context& context, const ImGuiLayer& ui) : context_(&context), ui_(&ui) {}

void FrameComposer::resize(VkExtent2D extent) {
  framebuffer_ = {};
  gpu::ImageDesc desc;
  desc.width = extent.width;
  desc.height = extent.height;
  desc.format = ImGuiLayer::kFormat;
  desc.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  frame_ = gpu::Image(*context_, desc, "viewer frame");
  const VkImageView view = frame_.view();
  VkFramebufferCreateInfo info{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
  info.renderPass = ui_->renderPass();
  info.attachmentCount = 1;
  info.pAttachments = &view;
  info.width = extent.width;
  info.height = extent.height;
  info.layers = 1;
  VkFramebuffer framebuffer = VK_NULL_HANDLE;
  FACSIMILE_VK_CHECK(vkCreateFramebuffer(context_->device(), &info, nullptr, &framebuffer));
  framebuffer_ = gpu::Framebuffer(context_->device(), framebuffer);
  extent_ = extent;
}

void FrameComposer::setVideo(const ImageRGBA& video) {
  const VkDeviceSize bytes = video.data.size();
  if (bytes == 0) {
    videoWidth_ = videoHeight_ = 0;
    return;
  }
  if (!video_ || video_.size() < bytes)
    video_ = gpu::Buffer(*context_, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, gpu::MemoryUse::Upload, "video panel");
  video_.write(video.data.data(), video.data.size());
  videoWidth_ = video.width;
  videoHeight_ = video.height;
}

VkImage FrameComposer::record(VkCommandBuffer cmd, VkExtent2D extent, const render::RenderTarget* face, Rect faceAt,
                              Rect videoAt) {
  if (!frame_ || extent.width != extent_.width || extent.height != extent_.height) resize(extent);
  const VkImage image = frame_.handle();
  // The last frame's contents are not needed: everything is drawn anew.
  gpu::imageBarrier(cmd, image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                    VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_TRANSFER_BIT, 0,
                    VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
  VkClearColorValue clear;
  std::copy(std::begin(kBackground), std::end(kBackground), clear.float32);
  const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  vkCmdClearColorImage(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &clear, 1, &range);
  // The panels' copies land on the cleared pixels: write after write.
  gpu::imageBarrier(cmd, image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                    VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                    VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
  const VkImageSubresourceLayers layers{VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  if (face) {
    const VkExtent3D size = clipped(faceAt, face->width(), face->height(), extent);
    if (size.width > 0) {
      VkImageCopy region{};
      region.srcSubresource = layers;
      region.dstSubresource = layers;
      region.dstOffset = {faceAt.x, faceAt.y, 0};
      region.extent = size;
      vkCmdCopyImage(cmd, face->colour().handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, image,
                     VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    }
  }
  if (videoWidth_ > 0) {
    const VkExtent3D size = clipped(videoAt, videoWidth_, videoHeight_, extent);
    if (size.width > 0) {
      VkBufferImageCopy region{};
      region.bufferRowLength = static_cast<uint32_t>(videoWidth_);
      region.imageSubresource = layers;
      region.imageOffset = {videoAt.x, videoAt.y, 0};
      region.imageExtent = size;
      vkCmdCopyBufferToImage(cmd, video_.handle(), image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    }
  }
  ui_->record(cmd, framebuffer_.get(), extent);
  return image;
}

}  // namespace facsimile::app::view
