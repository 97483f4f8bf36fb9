// Dear ImGui on the viewer's window: the library's context with its GLFW backend
// (input, chained after render::Window's own callbacks) and its Vulkan backend,
// drawing into an RGBA8 image that already holds the viewer's panels (loadOp LOAD),
// so the controls sit beside the face and the video in one frame. The frame then goes
// to the window through render::Presenter like any other.
//
// Debian's ImGui 1.86 Vulkan backend draws only its font texture (no user textures),
// which is why the panels are copied into the image rather than drawn as ImGui images.
// One layer per process: ImGui's backends are global.
#pragma once

#include <vulkan/vulkan.h>

#include "gpu/handles.h"

namespace facsimile::gpu {
class Context;
}
namespace facsimile::render {
class Window;
}

namespace facsimile::app::view {

using DescriptorPool = gpu::DeviceHandle<VkDescriptorPool, vkDestroyDescriptorPool>;

class ImGuiLayer {
 public:
  static constexpr VkFormat kFormat = VK_FORMAT_R8G8B8A8_UNORM;

  ImGuiLayer(const gpu::Context& context, render::Window& window);
  ~ImGuiLayer();
  ImGuiLayer(const ImGuiLayer&) = delete;
  ImGuiLayer& operator=(const ImGuiLayer&) = delete;

  // Starts a UI frame (after the window's events were polled): ImGui:: calls build it.
  void beginFrame();
  // Ends it (ImGui::Render); call once per beginFrame, whether or not it is drawn.
  void endFrame();
  // Records the last ended frame's drawing into `framebuffer` (made for renderPass()
  // on an image of kFormat and `extent`, in TRANSFER_DST_OPTIMAL with its transfer
  // writes done). The image ends in TRANSFER_SRC_OPTIMAL, ready to be copied out.
  void record(VkCommandBuffer cmd, VkFramebuffer framebuffer, VkExtent2D extent) const;

  [[nodiscard]] VkRenderPass renderPass() const { return renderPass_.get(); }

 private:
  void shutdown();

  const gpu::Context* context_;
  gpu::RenderPass renderPass_;
  DescriptorPool pool_;
  bool glfwReady_ = false, vulkanReady_ = false;
};

}  // namespace facsimile::app::view
