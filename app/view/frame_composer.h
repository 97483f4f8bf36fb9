// One frame of the viewer, composed on the GPU into a window-sized RGBA8 image: the
// background, the 3D face copied in from the renderer's offscreen target (exactly
// the headless render, at the face panel's size), the video panel's pixels copied in
// from the host, then Dear ImGui's controls drawn over the rest (ImGuiLayer). The
// image is what render::Presenter copies to the window (and reads for screenshots).
#pragma once

#include <vulkan/vulkan.h>

#include <optional>

#include "app/view/layout.h"
#include "core/image_rgba.h"
#include "gpu/buffer.h"
#include "gpu/handles.h"
#include "gpu/image.h"

namespace facsimile::gpu {
class Context;
}
namespace facsimile::render {
class RenderTarget;
}

namespace facsimile::app::view {

class ImGuiLayer;

class FrameComposer {
 public:
  // The window's background where no panel or control is (ImGui's dark style's).
  static constexpr float kBackground[4] = {0.06f, 0.06f, 0.07f, 1.0f};

  FrameComposer(const gpu::Context& context, const ImGuiLayer& ui);

  // Writes `video` into the upload buffer; call once the previous frame is done.
  void setVideo(const ImageRGBA& video);
  // Records the frame of `extent` into `cmd` and returns its image (TRANSFER_SRC_OPTIMAL).
  // `face` is a target the renderer has just recorded into (null: no face panel),
  // placed at faceAt; the last setVideo()'s pixels go at videoAt. A panel reaching
  // past the image is clipped.
  VkImage record(VkCommandBuffer cmd, VkExtent2D extent, const render::RenderTarget* face, Rect faceAt, Rect videoAt);

 private:
  void resize(VkExtent2D extent);

  const gpu::Context* context_;
  const ImGuiLayer* ui_;
  VkExtent2D extent_{};
  gpu::Image frame_;
  gpu::Framebuffer framebuffer_;
  gpu::Buffer video_;
  int videoWidth_ = 0, videoHeight_ = 0;
};

}  // namespace facsimile::app::view
