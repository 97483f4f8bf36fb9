// Presenter — shows the Renderer's frames in a Window: each frame is rendered
// offscreen at the window's size, exactly as a headless render, then copied (blitted,
// converting RGBA to the surface's BGRA where needed) into the acquired swapchain
// image and presented.
//
// Why offscreen and a copy rather than drawing into the swapchain image: one render
// pass, one set of pipelines and one colour format for both uses, whatever format the
// surface picks; what the window shows is byte for byte what `facsimile render`
// writes; and the copy is small next to rasterising on lavapipe.
//
// One frame in flight: the renderer writes its vertex buffer on the host, so a frame
// waits for the previous one before recording.
#pragma once

#include <functional>
#include <glm/vec3.hpp>
#include <memory>
#include <span>
#include <vector>

#include "core/image_rgba.h"
#include "gpu/buffer.h"
#include "gpu/handles.h"
#include "render/renderer.h"
#include "render/swapchain.h"
#include "render/window.h"

namespace facsimile::render {

class Presenter {
 public:
  Presenter(const gpu::Context& context, Window& window);
  ~Presenter();
  Presenter(const Presenter&) = delete;
  Presenter& operator=(const Presenter&) = delete;

  // Renders `positions` as `view` says (its size replaced by the window's) and presents
  // it. With `capture`, also reads back the image given to the window into it. Returns
  // false when no frame could be shown (the window is minimised or was resized
  // meanwhile; the next call uses the new size).
  bool present(Renderer& renderer, std::span<const glm::vec3> positions, View view, ImageRGBA* capture = nullptr);

  // The same for a frame recorded by the caller (the viewer composes panels and Dear
  // ImGui into one image): `record` is called once the previous frame is done, with
  // the command buffer and the window's size, records a frame of that size and
  // returns the RGBA8 image (kColourFormat) that holds it, left in
  // TRANSFER_SRC_OPTIMAL with its writes made available to transfers.
  using FrameRecorder = std::function<VkImage(VkCommandBuffer cmd, VkExtent2D extent)>;
  bool present(const FrameRecorder& record, ImageRGBA* capture = nullptr);

  // Waits until the last frame is done (before the renderer's mesh or texture change).
  void waitIdle();

  // How many swapchains this presenter has made (one, plus one per resize).
  [[nodiscard]] int swapchainsMade() const { return swapchainsMade_; }

 private:
  void recreate();
  void recordCopy(VkCommandBuffer cmd, VkImage source, VkImage image, bool capture);

  const gpu::Context* context_;
  Window* window_;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  gpu::Fence frameDone_;
  gpu::Semaphore imageAcquired_;
  std::vector<gpu::Semaphore> renderDone_;  // one per swapchain image
  std::unique_ptr<Swapchain> swapchain_;
  gpu::Buffer capture_;
  bool blit_ = false;     // formats differ: vkCmdBlitImage converts, else a plain copy
  bool stale_ = false;    // recreate before the next frame
  VkExtent2D madeFor_{};  // the window size the swapchain was made for
  int swapchainsMade_ = 0;
};

}  // namespace facsimile::render
