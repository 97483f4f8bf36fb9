#include "render/presenter.h"

#include <algorithm>
#include <limits>
#include <string>

#include "gpu/check.h"
#include "gpu/context.h"
#include "gpu/image.h"
#include "gpu/kernel.h"
#include "render/face_pipelines.h"

namespace facsimile::render {

namespace {

gpu::Semaphore makeSemaphore(const gpu::Context& context) {
  VkSemaphoreCreateInfo info{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
  VkSemaphore semaphore = VK_NULL_HANDLE;
  FACSIMILE_VK_CHECK(vkCreateSemaphore(context.device(), &info, nullptr, &semaphore));
  return gpu::Semaphore(context.device(), semaphore);
}

bool isBgra(VkFormat format) {
  return format == VK_FORMAT_B8G8R8A8_UNORM || format == VK_FORMAT_B8G8R8A8_SRGB;
}

}  // namespace

Presenter::Presenter(const gpu::Context& context, Window& window) : context_(&context), window_(&window) {
  VkCommandBufferAllocateInfo allocate{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  allocate.commandPool = context.commandPool();
  allocate.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  allocate.commandBufferCount = 1;
  FACSIMILE_VK_CHECK(vkAllocateCommandBuffers(context.device(), &allocate, &cmd_));

  VkFenceCreateInfo fence{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  fence.flags = VK_FENCE_CREATE_SIGNALED_BIT;  // no frame is pending at the start
  VkFence handle = VK_NULL_HANDLE;
  FACSIMILE_VK_CHECK(vkCreateFence(context.device(), &fence, nullptr, &handle));
  frameDone_ = gpu::Fence(context.device(), handle);
  imageAcquired_ = makeSemaphore(context);
  recreate();
}

Presenter::~Presenter() {
  vkDeviceWaitIdle(context_->device());
  if (cmd_) vkFreeCommandBuffers(context_->device(), context_->commandPool(), 1, &cmd_);
}

void Presenter::waitIdle() {
  const VkFence fence = frameDone_.get();
  FACSIMILE_VK_CHECK(vkWaitForFences(context_->device(), 1, &fence, VK_TRUE, std::numeric_limits<uint64_t>::max()));
}

void Presenter::recreate() {
  const VkExtent2D size = window_->framebufferSize();
  if (size.width == 0 || size.height == 0) return;  // minimised: keep the old one (or none)
  FACSIMILE_VK_CHECK(vkDeviceWaitIdle(context_->device()));
  madeFor_ = size;
  std::unique_ptr<Swapchain> old = std::move(swapchain_);
  swapchain_ = std::make_unique<Swapchain>(*context_, window_->surface(), size, old ? old->handle() : VK_NULL_HANDLE);
  old.reset();
  ++swapchainsMade_;
  renderDone_.clear();
  for (size_t i = 0; i < swapchain_->images().size(); ++i) renderDone_.push_back(makeSemaphore(*context_));
  blit_ = swapchain_->format() != FacePipelines::kColourFormat;
  if (blit_ && !(gpu::optimalFeatures(*context_, swapchain_->format()) & VK_FORMAT_FEATURE_BLIT_DST_BIT))
    throw Error("the window's image format " + std::to_string(swapchain_->format()) +
                " cannot be blitted to, and it is not RGBA8");
  stale_ = false;
}

void Presenter::recordCopy(VkCommandBuffer cmd, VkImage source, VkImage image, bool capture) {
  const VkExtent2D extent = swapchain_->extent();
  gpu::imageBarrier(cmd, image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                    VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_TRANSFER_BIT, 0,
                    VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
  const VkImageSubresourceLayers layers{VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  if (blit_) {
    VkImageBlit region{};
    region.srcSubresource = layers;
    region.dstSubresource = layers;
    region.srcOffsets[1] = {static_cast<int32_t>(extent.width), static_cast<int32_t>(extent.height), 1};
    region.dstOffsets[1] = region.srcOffsets[1];
    vkCmdBlitImage(cmd, source, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1,
                   &region, VK_FILTER_NEAREST);
  } else {
    VkImageCopy region{};
    region.srcSubresource = layers;
    region.dstSubresource = layers;
    region.extent = {extent.width, extent.height, 1};
    vkCmdCopyImage(cmd, source, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1,
                   &region);
  }

  VkImageLayout layout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
  if (capture) {
    VkBufferImageCopy region{};
    region.imageSubresource = layers;
    region.imageExtent = {extent.width, extent.height, 1};
    if (swapchain_->readable()) {
      // Read what the window was given, after the copy into it.
      gpu::imageBarrier(cmd, image, VK_IMAGE_ASPECT_COLOR_BIT, layout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                        VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                        VK_ACCESS_TRANSFER_READ_BIT);
      layout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
      vkCmdCopyImageToBuffer(cmd, image, layout, capture_.handle(), 1, &region);
    } else {
      // The surface forbids reading its images: the frame that was copied into it.
      vkCmdCopyImageToBuffer(cmd, source, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, capture_.handle(), 1, &region);
    }
    gpu::transferToHostBarrier(cmd);
  }
  gpu::imageBarrier(cmd, image, VK_IMAGE_ASPECT_COLOR_BIT, layout, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                    VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT,
                    0);
}

bool Presenter::present(Renderer& renderer, std::span<const glm::vec3> positions, View view, ImageRGBA* capture) {
  return present(
      [&](VkCommandBuffer cmd, VkExtent2D extent) {
        view.width = static_cast<int>(extent.width);
        view.height = static_cast<int>(extent.height);
        renderer.record(cmd, positions, view);
        return renderer.target().colour().handle();
      },
      capture);
}

bool Presenter::present(const FrameRecorder& record, ImageRGBA* capture) {
  // Not every window system reports a resize as an out-of-date swapchain: compare too.
  const VkExtent2D now = window_->framebufferSize();
  if (now.width == 0 || now.height == 0) return false;  // minimised
  if (stale_ || !swapchain_ || now.width != madeFor_.width || now.height != madeFor_.height) recreate();
  if (!swapchain_ || stale_) return false;

  waitIdle();  // the previous frame is done with the vertex buffer and the target
  uint32_t index = 0;
  const VkResult acquired =
      vkAcquireNextImageKHR(context_->device(), swapchain_->handle(), std::numeric_limits<uint64_t>::max(),
                            imageAcquired_.get(), VK_NULL_HANDLE, &index);
  if (acquired == VK_ERROR_OUT_OF_DATE_KHR) {
    stale_ = true;
    return false;
  }
  if (acquired != VK_SUBOPTIMAL_KHR) FACSIMILE_VK_CHECK(acquired);

  const VkExtent2D extent = swapchain_->extent();
  const VkDeviceSize captureBytes = static_cast<VkDeviceSize>(extent.width) * extent.height * 4;
  if (capture && (!capture_ || capture_.size() != captureBytes))
    capture_ = gpu::Buffer(*context_, captureBytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryUse::Readback,
                           "window capture");

  FACSIMILE_VK_CHECK(vkResetCommandBuffer(cmd_, 0));
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  FACSIMILE_VK_CHECK(vkBeginCommandBuffer(cmd_, &begin));
  const VkImage frame = record(cmd_, extent);
  recordCopy(cmd_, frame, swapchain_->images()[index], capture != nullptr);
  FACSIMILE_VK_CHECK(vkEndCommandBuffer(cmd_));

  const VkSemaphore wait = imageAcquired_.get();
  const VkSemaphore signal = renderDone_[index].get();
  const VkPipelineStageFlags waitStage = VK_PIPELINE_STAGE_TRANSFER_BIT;  // the copy into the image
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.waitSemaphoreCount = 1;
  submit.pWaitSemaphores = &wait;
  submit.pWaitDstStageMask = &waitStage;
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd_;
  submit.signalSemaphoreCount = 1;
  submit.pSignalSemaphores = &signal;
  const VkFence fence = frameDone_.get();
  FACSIMILE_VK_CHECK(vkResetFences(context_->device(), 1, &fence));
  FACSIMILE_VK_CHECK(vkQueueSubmit(context_->queue(), 1, &submit, fence));

  const VkSwapchainKHR swapchain = swapchain_->handle();
  VkPresentInfoKHR info{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  info.waitSemaphoreCount = 1;
  info.pWaitSemaphores = &signal;
  info.swapchainCount = 1;
  info.pSwapchains = &swapchain;
  info.pImageIndices = &index;
  const VkResult presented = vkQueuePresentKHR(context_->queue(), &info);
  if (presented == VK_ERROR_OUT_OF_DATE_KHR || presented == VK_SUBOPTIMAL_KHR || acquired == VK_SUBOPTIMAL_KHR)
    stale_ = true;
  else
    FACSIMILE_VK_CHECK(presented);

  if (capture) {
    waitIdle();
    const int width = static_cast<int>(extent.width), height = static_cast<int>(extent.height);
    if (capture->width != width || capture->height != height) *capture = ImageRGBA(width, height);
    capture_.read(capture->data.data(), capture->data.size());
    if (swapchain_->readable() && isBgra(swapchain_->format()))
      for (size_t i = 0; i < capture->data.size(); i += 4) std::swap(capture->data[i], capture->data[i + 2]);
  }
  return true;
}

}  // namespace facsimile::render
