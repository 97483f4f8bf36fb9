#include "render/face_texture.h"

#include <string>

#include "core/error.h"
#include "gpu/context.h"
#include "gpu/submission.h"

namespace facsimile::render {

FaceTexture::FaceTexture(const gpu::Context& context)
    : context_(&context), sampler_(gpu::makeLinearSampler(context, "face texture sampler")) {}

void FaceTexture::upload(const ImageRGBA& texture) {
  const std::string size = std::to_string(texture.width) + "x" + std::to_string(texture.height);
  if (texture.width < 1 || texture.height < 1 || texture.data.size() != texture.pixels() * 4)
    throw InputError("face texture " + size + ": empty, or its data is not width x height x 4 bytes");
  const uint32_t limit = context_->limits().maxImageDimension2D;
  if (static_cast<uint32_t>(texture.width) > limit || static_cast<uint32_t>(texture.height) > limit)
    throw InputError("face texture " + size + ": beyond the device's limit of " + std::to_string(limit) +
                     " (maxImageDimension2D)");

  const auto w = static_cast<uint32_t>(texture.width), h = static_cast<uint32_t>(texture.height);
  if (!image_ || image_.width() != w || image_.height() != h) {
    image_ = gpu::Image(*context_,
                        {w, h, VK_FORMAT_R8G8B8A8_UNORM, VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                         VK_IMAGE_ASPECT_COLOR_BIT},
                        "face texture");
    staging_ = gpu::Buffer(*context_, texture.data.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT, gpu::MemoryUse::Upload,
                           "face texture staging");
  }
  staging_.write(texture.data.data(), texture.data.size());

  gpu::Submission submission(*context_);
  VkCommandBuffer cmd = submission.begin();
  gpu::imageBarrier(cmd, image_.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                    VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT, 0,
                    VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {w, h, 1};
  vkCmdCopyBufferToImage(cmd, staging_.handle(), image_.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
  gpu::imageBarrier(cmd, image_.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                    VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_TRANSFER_BIT,
                    VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
  submission.submitAndWait();
}

}  // namespace facsimile::render
