#include "synth/sequence_renderer.h"

#include <algorithm>
#include <cmath>
#include <glm/vec4.hpp>
#include <string>

#include "core/error.h"
#include "render/render_target.h"

namespace facsimile::synth {

ImageF toGray(const ImageRGBA& image) {
  ImageF out(image.width, image.height, 1);
  for (size_t i = 0; i < image.pixels(); ++i) {
    const uint8_t* p = &image.data[i * 4];
    out.data[i] = 0.299f * p[0] + 0.587f * p[1] + 0.114f * p[2];
  }
  return out;
}

SequenceRenderer::SequenceRenderer(const gpu::Context& context, const face::FaceMesh& mesh,
                                   const face::AuBasis& basis, const ImageRGBA& texture, int width, int height,
                                   double faceHeight)
    : mesh_(&mesh), basis_(&basis), renderer_(context) {
  render::checkRenderSize(context, width, height);
  const float target = faceHeight > 0.0 ? static_cast<float>(faceHeight) : kFaceHeightShare * height;
  if (faceHeight > 0.0 && faceHeight > kFaceHeightShare * height)
    throw InputError("a " + std::to_string(static_cast<int>(std::lround(faceHeight))) + "-px face does not fit a " +
                     std::to_string(width) + "x" + std::to_string(height) + " frame (at most " +
                     std::to_string(static_cast<int>(kFaceHeightShare * height)) + " px)");
  renderer_.setMesh(mesh);
  renderer_.setTexture(texture);
  view_.mode = render::RenderMode::Textured;
  view_.width = width;
  view_.height = height;
  const float aspect = static_cast<float>(width) / static_cast<float>(height);
  view_.camera = render::Camera::framing(mesh.positions, aspect);
  // Camera::framing fits the face's bounding sphere, which leaves it small in a
  // landscape frame; zoom until the projected face spans kFaceHeightShare of the
  // height (the projection is nearly proportional to 1/distance, so two rounds land
  // within a pixel), then cap it so that its width stays inside the frame too.
  for (int round = 0; round < 3; ++round) {
    float top = 1e9f, bottom = -1e9f, left = 1e9f, right = -1e9f;
    for (const glm::vec3& p : mesh.positions) {
      const glm::vec2 q = project(p);
      top = std::min(top, q.y), bottom = std::max(bottom, q.y);
      left = std::min(left, q.x), right = std::max(right, q.x);
    }
    const float spanY = std::max(bottom - top, 1.0f), spanX = std::max(right - left, 1.0f);
    view_.camera.zoom(std::min(target / spanY, 0.95f * width / spanX));
  }
  positions_.resize(mesh.vertexCount());
}

glm::vec2 SequenceRenderer::project(const glm::vec3& point) const {
  const float aspect = static_cast<float>(view_.width) / static_cast<float>(view_.height);
  const glm::vec4 clip = view_.camera.projection(aspect) * view_.camera.view() * glm::vec4(point, 1.0f);
  // Vulkan clip space: x right, y down (the projection flips it), both -1..1 over the
  // frame; pixel centres at half-integers of the viewport, so pixel index = that - 0.5.
  const float x = (clip.x / clip.w * 0.5f + 0.5f) * view_.width - 0.5f;
  const float y = (clip.y / clip.w * 0.5f + 0.5f) * view_.height - 0.5f;
  return {x, y};
}

ImageF SequenceRenderer::render(const face::AuIntensities& intensities) {
  face::deform(*mesh_, *basis_, intensities, positions_);
  renderer_.render(positions_, view_, colour_);
  return toGray(colour_);
}

motion::FaceRegions SequenceRenderer::neutralRegions() const {
  using motion::Point;
  using motion::RegionId;
  const face::FaceMesh& m = *mesh_;
  auto at = [&](const char* name) {
    const glm::vec2 q = project(m.point(name));
    return Point{q.x, q.y};
  };
  motion::FaceRegions r;

  // Face: a quad from temple to temple at the brows' height down to the chin, the
  // lower edge narrowed to the jaw (as the cascade-box regions of anthropometric.h).
  // The feature regions are cut out of it when the head's motion is fitted.
  const Point templeR = at("contour_00"), templeL = at("contour_11");
  const Point jawR = at("contour_03"), jawL = at("contour_08");
  const Point chinR = at("contour_05"), chinL = at("contour_06");
  const Point browTop = at("brow_left_middle"), forehead = at("forehead_top");
  const double chin = 0.5 * (chinR.y + chinL.y);
  const double top = browTop.y - 0.35 * (browTop.y - forehead.y);
  const double bottom = chin - 0.1 * (chin - at("lower_lip_outer").y);
  r[RegionId::Face] = {{templeR.x, top}, {templeL.x, top}, {jawL.x, bottom}, {jawR.x, bottom}};

  // Eyes: the box through the corners and the lid midpoints, widened by a fifth of
  // the eye's width and heightened by half its height: the lids' whole travel (a
  // raised upper lid, AU05; a closed one, AU45) stays inside.
  for (const auto& [id, side] : {std::pair{RegionId::EyeLeft, "left"}, std::pair{RegionId::EyeRight, "right"}}) {
    const std::string eye = std::string("eye_") + side + "_";
    const Point inner = at((eye + "inner").c_str()), outer = at((eye + "outer").c_str());
    const Point upper = at((eye + "top").c_str()), lower = at((eye + "bottom").c_str());
    const double x0 = std::min(inner.x, outer.x), x1 = std::max(inner.x, outer.x);
    const double mx = 0.2 * (x1 - x0), my = 0.5 * (lower.y - upper.y);
    r[id] = {{x0 - mx, upper.y - my}, {x1 + mx, upper.y - my}, {x1 + mx, lower.y + my}, {x0 - mx, lower.y + my}};
  }

  // Brows: a band along inner, middle and outer points, as thick as a third of the
  // brow-to-eye distance above and below: the brow's dark hair and the skin round it.
  for (const auto& [id, side] : {std::pair{RegionId::BrowLeft, "left"}, std::pair{RegionId::BrowRight, "right"}}) {
    const std::string brow = std::string("brow_") + side + "_";
    const Point inner = at((brow + "inner").c_str()), middle = at((brow + "middle").c_str());
    const Point outer = at((brow + "outer").c_str());
    const Point eyeTop = at((std::string("eye_") + side + "_top").c_str());
    const double t = std::max(3.0, (eyeTop.y - middle.y) / 3.0);
    // Image order, left to right along the top, then back along the bottom.
    const Point a = inner.x < outer.x ? inner : outer, b = inner.x < outer.x ? outer : inner;
    const double extend = 0.08 * (b.x - a.x);
    r[id] = {{a.x - extend, a.y - t}, {middle.x, middle.y - t}, {b.x + extend, b.y - t},
             {b.x + extend, b.y + t}, {middle.x, middle.y + t}, {a.x - extend, a.y + t}};
  }

  // Mouth: round the lips' outer edge, corners a little outside the corners, the
  // lower lip's curve through its outer midpoint.
  const Point cornerR = at("mouth_right_corner"), cornerL = at("mouth_left_corner");
  const Point peakR = at("upper_lip_right_peak"), peakL = at("upper_lip_left_peak");
  const Point upperMid = at("upper_lip_outer"), lowerMid = at("lower_lip_outer");
  const double w = cornerL.x - cornerR.x, pad = std::max(2.0, 0.08 * w);
  // The lower edge mirrors the upper one (points below the peaks), so that the
  // middle of the outline — what the corners are measured against — is as much lower
  // lip as upper: an opening jaw moves the middle with the corners' own mean.
  const double cornerY = 0.5 * (cornerR.y + cornerL.y);
  const double lowerY = lowerMid.y + pad;
  const double belowPeaks = cornerY + 0.85 * (lowerY - cornerY);
  r[RegionId::Mouth] = {{cornerR.x - pad, cornerR.y}, {peakR.x, peakR.y - pad},     {upperMid.x, upperMid.y - pad},
                        {peakL.x, peakL.y - pad},     {cornerL.x + pad, cornerL.y}, {peakL.x, belowPeaks},
                        {lowerMid.x, lowerY},         {peakR.x, belowPeaks}};
  motion::validateRegions(r, view_.width, view_.height, "the synthetic face's regions");
  return r;
}

}  // namespace facsimile::synth
