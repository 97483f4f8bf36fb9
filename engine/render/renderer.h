// Renderer — draws a face (face::FaceMesh with deformed positions) offscreen in one of
// three modes (render/render_mode.h) and reads it back as RGBA8, or records the same
// drawing for a presenter that shows it in a window (render/presenter.h).
//
// Everything is kept across frames: the pipelines are shared per device
// (FacePipelines), the mesh's buffers stay while its topology does, the target while
// the size does, so a frame allocates nothing on the GPU or the host.
#pragma once

#include <vulkan/vulkan.h>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <optional>
#include <span>

#include "core/image_rgba.h"
#include "gpu/submission.h"
#include "render/camera.h"
#include "render/face_texture.h"
#include "render/mesh_buffers.h"
#include "render/render_mode.h"
#include "render/render_target.h"

namespace facsimile::face {
struct FaceMesh;
}

namespace facsimile::render {

class FacePipelines;

struct View {
  Camera camera;
  RenderMode mode = RenderMode::Flat;
  int width = 512;
  int height = 512;
};

class Renderer {
 public:
  // Background colours: the wireframe is dark lines on paper, as in the paper's Fig. 2.
  static constexpr glm::vec4 kPaper{0.96f, 0.96f, 0.94f, 1.0f};
  static constexpr glm::vec4 kInk{0.10f, 0.10f, 0.13f, 1.0f};
  static constexpr glm::vec4 kBackdrop{0.17f, 0.18f, 0.20f, 1.0f};
  static constexpr float kAmbient = 0.3f;

  explicit Renderer(const gpu::Context& context);

  // The mesh to draw (checked: InputError on mismatched counts or bad indices).
  void setMesh(const face::FaceMesh& mesh);
  // The texture of the textured mode, sampled at the mesh's uvs.
  void setTexture(const ImageRGBA& texture);

  // Renders `positions` (one per mesh vertex) as `view` says and reads the frame back.
  // The size is checked (checkRenderSize) before anything is allocated or written.
  [[nodiscard]] ImageRGBA render(std::span<const glm::vec3> positions, const View& view);
  // The same into `out`, reusing its storage when the size is unchanged.
  void render(std::span<const glm::vec3> positions, const View& view, ImageRGBA& out);

  // For presenters: writes the frame's vertex data and records its drawing into `cmd`
  // (checks as render()). The colour image ends in TRANSFER_SRC_OPTIMAL, ready to be
  // copied; the caller submits, and waits for it before the next record() or set*().
  void record(VkCommandBuffer cmd, std::span<const glm::vec3> positions, const View& view);
  // The target of the last record() (valid until a record() of another size).
  [[nodiscard]] const RenderTarget& target() const;

 private:
  const gpu::Context* context_;
  const FacePipelines* pipelines_;
  MeshBuffers mesh_;
  FaceTexture texture_;
  std::optional<RenderTarget> target_;
  gpu::Submission submission_;
};

}  // namespace facsimile::render
