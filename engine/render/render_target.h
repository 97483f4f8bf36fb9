// RenderTarget — what one rendered frame is drawn into: an RGBA8 colour image, a depth
// image and their framebuffer, plus a host-visible buffer the colour is copied to for
// reading back. Made for one size and kept while the size stays the same.
#pragma once

#include <cstdint>

#include "gpu/buffer.h"
#include "gpu/handles.h"
#include "gpu/image.h"

namespace facsimile::render {

// The most pixels one frame may have: colour, depth, readback and the returned image
// take 4 bytes a pixel each, so this bounds a frame's memory near 512 MiB.
constexpr uint64_t kMaxRenderPixels = uint64_t{1} << 25;  // 32 Mpx, e.g. 8192 x 4096

// Throws InputError naming the size and the limit unless a width x height frame can be
// rendered on this device: both at least 1, within maxImageDimension2D and
// maxFramebufferWidth/Height, and at most kMaxRenderPixels. Nothing is allocated.
void checkRenderSize(const gpu::Context& context, int width, int height);

class RenderTarget {
 public:
  // Checks the size first (checkRenderSize), then allocates.
  RenderTarget(const gpu::Context& context, VkRenderPass pass, VkFormat depthFormat, int width, int height);

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] const gpu::Image& colour() const { return colour_; }
  [[nodiscard]] VkFramebuffer framebuffer() const { return framebuffer_.get(); }
  [[nodiscard]] const gpu::Buffer& readback() const { return readback_; }

  // Records the copy of the colour image (in TRANSFER_SRC_OPTIMAL, as the render pass
  // leaves it) into the readback buffer, and makes it visible to the host.
  void recordReadback(VkCommandBuffer cmd) const;

 private:
  int width_, height_;
  gpu::Image colour_;
  gpu::Image depth_;
  gpu::Framebuffer framebuffer_;
  gpu::Buffer readback_;
};

}  // namespace facsimile::render
