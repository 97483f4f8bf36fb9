// FaceTexture — the face's ImageRGBA on the GPU, ready to be sampled: uploaded through
// a staging buffer in one submission, kept (image and staging both) while later
// uploads have the same size.
#pragma once

#include "core/image_rgba.h"
#include "gpu/buffer.h"
#include "gpu/handles.h"
#include "gpu/image.h"

namespace facsimile::render {

class FaceTexture {
 public:
  explicit FaceTexture(const gpu::Context& context);

  // Uploads `texture` (InputError if it is empty or beyond maxImageDimension2D) and
  // waits for the copy; the GPU must not be sampling the old one.
  void upload(const ImageRGBA& texture);
  [[nodiscard]] bool loaded() const { return static_cast<bool>(image_); }
  [[nodiscard]] VkImageView view() const { return image_.view(); }
  [[nodiscard]] VkSampler sampler() const { return sampler_.get(); }

 private:
  const gpu::Context* context_;
  gpu::Sampler sampler_;
  gpu::Buffer staging_;
  gpu::Image image_;
};

}  // namespace facsimile::render
