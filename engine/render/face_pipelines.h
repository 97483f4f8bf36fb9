// FacePipelines — the graphics pipelines that draw a face, compiled once per device
// (Context::perDevice: lavapipe takes hundreds of milliseconds per pipeline) and
// shared by every Renderer on it, with the render pass they are built for.
//
// One render pass: an RGBA8 colour attachment that ends ready to be copied out (read
// back, or blitted to a swapchain image) and a depth attachment. Viewport and scissor
// are dynamic, so one set of pipelines serves every image size.
#pragma once

#include <vulkan/vulkan.h>

#include "gpu/handles.h"

namespace facsimile::gpu {
class Context;
}

namespace facsimile::render {

class FacePipelines {
 public:
  static constexpr VkFormat kColourFormat = VK_FORMAT_R8G8B8A8_UNORM;

  explicit FacePipelines(const gpu::Context& context);

  [[nodiscard]] VkRenderPass renderPass() const { return renderPass_.get(); }
  [[nodiscard]] VkFormat depthFormat() const { return depthFormat_; }
  [[nodiscard]] VkPipelineLayout layout() const { return layout_.get(); }
  // Flat-shaded triangles, back faces culled.
  [[nodiscard]] VkPipeline flat() const { return flat_.get(); }
  // Textured triangles (the texture by push descriptor, set 0 binding 0), back faces culled.
  [[nodiscard]] VkPipeline textured() const { return textured_.get(); }
  // Hidden-line fill: both faces of every triangle in one colour, pushed back in depth
  // so the lines drawn on top of it win.
  [[nodiscard]] VkPipeline hiddenLineFill() const { return fill_.get(); }
  // The wireframe: a line list of the mesh's unique edges.
  [[nodiscard]] VkPipeline lines() const { return lines_.get(); }

 private:
  VkFormat depthFormat_;
  gpu::RenderPass renderPass_;
  gpu::DescriptorSetLayout setLayout_;
  gpu::PipelineLayout layout_;
  gpu::Pipeline flat_, textured_, fill_, lines_;
};

}  // namespace facsimile::render
