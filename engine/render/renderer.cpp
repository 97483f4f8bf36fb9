#include "render/renderer.h"

#include <array>
#include <cstring>

#include "core/error.h"
#include "face/face_mesh.h"
#include "gpu/context.h"
#include "graphics/face_shared.h"
#include "render/face_pipelines.h"

namespace facsimile::render {

Renderer::Renderer(const gpu::Context& context)
    : context_(&context),
      pipelines_(&context.perDevice<FacePipelines>()),
      mesh_(context),
      texture_(context),
      submission_(context) {}

void Renderer::setMesh(const face::FaceMesh& mesh) {
  mesh_.setMesh(mesh);
}

void Renderer::setTexture(const ImageRGBA& texture) {
  texture_.upload(texture);
}

const RenderTarget& Renderer::target() const {
  if (!target_) throw Error("renderer: no frame has been recorded yet");
  return *target_;
}

void Renderer::record(VkCommandBuffer cmd, std::span<const glm::vec3> positions, const View& view) {
  // Every check before anything is allocated or written.
  checkRenderSize(*context_, view.width, view.height);
  if (!mesh_.hasMesh()) throw Error("renderer: no mesh set (call setMesh first)");
  if (view.mode == RenderMode::Textured && !texture_.loaded())
    throw Error("renderer: the textured mode needs a texture (call setTexture first)");
  mesh_.setPositions(positions, view.mode == RenderMode::Textured);
  if (!target_ || target_->width() != view.width || target_->height() != view.height) {
    target_.reset();  // the old target's memory goes before the new one's is taken
    target_.emplace(*context_, pipelines_->renderPass(), pipelines_->depthFormat(), view.width, view.height);
  }

  const bool wire = view.mode == RenderMode::Wire;
  const glm::vec4 background = wire ? kPaper : kBackdrop;
  std::array<VkClearValue, 2> clears{};
  std::memcpy(clears[0].color.float32, &background, sizeof(float) * 4);
  clears[1].depthStencil = {1.0f, 0};
  const VkExtent2D extent{static_cast<uint32_t>(view.width), static_cast<uint32_t>(view.height)};
  VkRenderPassBeginInfo begin{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  begin.renderPass = pipelines_->renderPass();
  begin.framebuffer = target_->framebuffer();
  begin.renderArea = {{0, 0}, extent};
  begin.clearValueCount = static_cast<uint32_t>(clears.size());
  begin.pClearValues = clears.data();
  vkCmdBeginRenderPass(cmd, &begin, VK_SUBPASS_CONTENTS_INLINE);

  const VkViewport viewport{0.0f, 0.0f, static_cast<float>(extent.width), static_cast<float>(extent.height),
                            0.0f, 1.0f};
  const VkRect2D scissor{{0, 0}, extent};
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &scissor);

  const float aspect = static_cast<float>(view.width) / static_cast<float>(view.height);
  shader::FacePush push{};
  push.viewProjection = view.camera.projection(aspect) * view.camera.view();
  push.light = glm::vec4(view.camera.lightDirection(), kAmbient);
  const VkPipelineLayout layout = pipelines_->layout();
  const VkShaderStageFlags stages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
  auto draw = [&](VkPipeline pipeline, bool edges, const glm::vec4& colour) {
    push.colour = colour;
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
    vkCmdPushConstants(cmd, layout, stages, 0, sizeof(push), &push);
    mesh_.bind(cmd, edges);
    vkCmdDrawIndexed(cmd, edges ? mesh_.edgeIndexCount() : mesh_.triangleIndexCount(), 1, 0, 0, 0);
  };

  switch (view.mode) {
    case RenderMode::Wire:
      // Hidden lines removed: the triangles fill the depth buffer in the paper's
      // colour first, so only the edges in front are drawn.
      draw(pipelines_->hiddenLineFill(), false, kPaper);
      draw(pipelines_->lines(), true, kInk);
      break;
    case RenderMode::Flat:
      draw(pipelines_->flat(), false, kBackdrop);
      break;
    case RenderMode::Textured: {
      VkDescriptorImageInfo image{texture_.sampler(), texture_.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
      VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
      write.dstBinding = 0;
      write.descriptorCount = 1;
      write.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
      write.pImageInfo = &image;
      context_->cmdPushDescriptorSet(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 1, &write);
      draw(pipelines_->textured(), false, kBackdrop);
      break;
    }
  }
  vkCmdEndRenderPass(cmd);
}

ImageRGBA Renderer::render(std::span<const glm::vec3> positions, const View& view) {
  ImageRGBA out;
  render(positions, view, out);
  return out;
}

void Renderer::render(std::span<const glm::vec3> positions, const View& view, ImageRGBA& out) {
  checkRenderSize(*context_, view.width, view.height);  // before `out` is touched
  VkCommandBuffer cmd = submission_.begin();
  record(cmd, positions, view);
  target_->recordReadback(cmd);
  submission_.submitAndWait();
  if (out.width != view.width || out.height != view.height || out.data.size() != out.pixels() * 4)
    out = ImageRGBA(view.width, view.height);
  target_->readback().read(out.data.data(), out.data.size());
}

}  // namespace facsimile::render
