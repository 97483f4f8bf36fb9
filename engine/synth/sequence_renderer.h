// Renders a face driven by Action Unit intensities into the greyscale frames of a
// synthetic video (the closed loop's input): the textured face through the graphics
// pass (render::Renderer), seen from the front by a camera framed once on the
// neutral face — a webcam close-up in which the face fills about 90% of the frame's
// height — so that an expression moves within the picture and never re-frames it.
//
// It also says where the tracker's six regions (paper §4.3, Fig. 9) lie in the first,
// neutral frame, from the face's own feature points projected by the same camera:
// tracking starts from regions that are right by construction.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <vector>

#include "core/image.h"
#include "core/image_rgba.h"
#include "face/action_units.h"
#include "face/face_mesh.h"
#include "motion/face_regions.h"
#include "render/renderer.h"

namespace facsimile::gpu {
class Context;
}

namespace facsimile::synth {

// The share of the frame's height the neutral face (chin to hairline) fills by
// default.
inline constexpr float kFaceHeightShare = 0.9f;

class SequenceRenderer {
 public:
  // `mesh` and `basis` are kept by reference and must outlive the renderer.
  // `faceHeight`: the neutral face's height (chin to hairline) in pixels, centred;
  // 0: kFaceHeightShare of the frame's. InputError if width×height cannot be
  // rendered on this device, or the face would not fit in the frame.
  SequenceRenderer(const gpu::Context& context, const face::FaceMesh& mesh, const face::AuBasis& basis,
                   const ImageRGBA& texture, int width, int height, double faceHeight = 0.0);

  // The face with these intensities (0..1), as grey 0..255 (ITU-R BT.601 luma).
  [[nodiscard]] ImageF render(const face::AuIntensities& intensities);

  // Pixel position (x right, y down) of a point in face units, through the camera.
  [[nodiscard]] glm::vec2 project(const glm::vec3& point) const;
  // The six regions on the neutral face (motion::FaceRegions, subject's left = image
  // right), inside the frame and valid (motion::validateRegions).
  [[nodiscard]] motion::FaceRegions neutralRegions() const;

  [[nodiscard]] const render::View& view() const { return view_; }

 private:
  const face::FaceMesh* mesh_;
  const face::AuBasis* basis_;
  render::Renderer renderer_;
  render::View view_;
  std::vector<glm::vec3> positions_;
  ImageRGBA colour_;
};

// The grey of a colour picture (0.299 R + 0.587 G + 0.114 B), 0..255.
ImageF toGray(const ImageRGBA& image);

}  // namespace facsimile::synth
