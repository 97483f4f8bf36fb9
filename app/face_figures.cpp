#include "app/face_figures.h"

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/flow_options.h"
#include "core/error.h"
#include "face/action_units.h"
#include "face/expressions.h"
#include "face/feature_points.h"
#include "face/generic_face.h"
#include "face/skin_texture.h"
#include "io/color_image.h"
#include "io/folder_lock.h"
#include "render/renderer.h"

namespace facsimile::app {

namespace {

// Where a face-unit point lands in the picture (Vulkan clip space: y down).
cv::Point2f project(const render::View& view, const glm::vec3& p) {
  const float aspect = static_cast<float>(view.width) / static_cast<float>(view.height);
  const glm::vec4 clip = view.camera.projection(aspect) * view.camera.view() * glm::vec4(p, 1.0f);
  return {(clip.x / clip.w * 0.5f + 0.5f) * static_cast<float>(view.width),
          (clip.y / clip.w * 0.5f + 0.5f) * static_cast<float>(view.height)};
}

void label(cv::Mat& mat, const std::string& text, cv::Point at, double scale, const cv::Scalar& colour) {
  cv::putText(mat, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255, 255), 3, cv::LINE_AA);
  cv::putText(mat, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

// The textured face, large, each fitting point a dot joined by a leader line to its
// name in a column beside the face: the subject's right half to the left, the left
// half and the midline to the right, names spread so none overlaps the next.
ImageRGBA fittingPoints(render::Renderer& renderer, const face::FaceMesh& mesh) {
  render::View view;
  view.mode = render::RenderMode::Textured;
  view.width = view.height = 1400;
  view.camera = render::Camera::framing(mesh.positions, 1.0f);
  cv::Mat mat = io::toBgra(renderer.render(mesh.positions, view));
  const cv::Scalar ink(120, 20, 20, 255), dot(0, 230, 255, 255), line(255, 255, 255, 200);  // BGRA
  float left = 1e9f, right = -1e9f;
  for (const glm::vec3& p : mesh.positions) {
    const cv::Point2f at = project(view, p);
    left = std::min(left, at.x), right = std::max(right, at.x);
  }
  struct Label {
    std::string name;
    cv::Point2f at;
    float y;
  };
  std::vector<Label> sides[2];
  for (std::string_view name : face::kFittingPoints) {
    const glm::vec3& p = mesh.point(name);
    sides[p.x < -0.02f ? 0 : 1].push_back({std::string(name), project(view, p), 0.0f});
  }
  constexpr float kSpacing = 24.0f;
  for (int side = 0; side < 2; ++side) {
    std::vector<Label>& labels = sides[side];
    std::sort(labels.begin(), labels.end(), [](const Label& a, const Label& b) { return a.at.y < b.at.y; });
    // Each name at its point's height, pushed down past the one above, then the
    // column shifted up by half its overshoot so it stays centred on the points.
    float previous = -1e9f, overshoot = 0.0f;
    for (Label& l : labels) {
      l.y = std::max(l.at.y, previous + kSpacing);
      overshoot = std::max(overshoot, l.y - l.at.y);
      previous = l.y;
    }
    for (Label& l : labels) l.y -= 0.5f * overshoot;
    for (const Label& l : labels) {
      int baseline = 0;
      const cv::Size size = cv::getTextSize(l.name, cv::FONT_HERSHEY_SIMPLEX, 0.55, 1, &baseline);
      const float anchor = side == 0 ? left - 40.0f : right + 40.0f;
      const cv::Point2f end(anchor, l.y);
      cv::line(mat, l.at, end, line, 1, cv::LINE_AA);
      const int x = side == 0 ? static_cast<int>(anchor) - size.width - 6 : static_cast<int>(anchor) + 6;
      label(mat, l.name, cv::Point(x, static_cast<int>(l.y) + size.height / 2), 0.55, ink);
    }
    for (const Label& l : labels) {
      cv::circle(mat, l.at, 6, cv::Scalar(0, 0, 0, 255), -1, cv::LINE_AA);
      cv::circle(mat, l.at, 4, dot, -1, cv::LINE_AA);
    }
  }
  label(mat, "the generic face: " + std::to_string(mesh.vertexCount()) + " vertices, " +
                 std::to_string(mesh.triangleCount()) + " triangles, 39 fitting points",
        cv::Point(24, 40), 0.9, ink);
  return io::fromMat(mat);
}

// Rows: wire, flat, textured; columns: neutral, then the six expressions.
ImageRGBA expressionSheet(render::Renderer& renderer, const face::FaceMesh& mesh, const face::AuBasis& basis) {
  constexpr int kCell = 256, kHeader = 34;
  std::vector<std::string> columns{"neutral"};
  for (const std::string& e : face::expressionNames()) columns.push_back(e);
  const render::RenderMode modes[] = {render::RenderMode::Wire, render::RenderMode::Flat, render::RenderMode::Textured};
  cv::Mat sheet(kHeader + 3 * kCell, static_cast<int>(columns.size()) * kCell, CV_8UC4, cv::Scalar(255, 255, 255, 255));
  render::View view;
  view.width = view.height = kCell;
  view.camera = render::Camera::framing(mesh.positions, 1.0f);
  view.camera.zoom(1.3f);  // the framing's margin is for turned heads; a sheet wants the face
  for (size_t c = 0; c < columns.size(); ++c) {
    const std::vector<glm::vec3> positions =
        c == 0 ? mesh.positions : face::deform(mesh, basis, face::expression(columns[c]));
    label(sheet, columns[c], cv::Point(static_cast<int>(c) * kCell + 12, 26), 0.8, cv::Scalar(20, 20, 20, 255));
    for (int r = 0; r < 3; ++r) {
      view.mode = modes[r];
      const cv::Mat cell = io::toBgra(renderer.render(positions, view));
      cell.copyTo(sheet(cv::Rect(static_cast<int>(c) * kCell, kHeader + r * kCell, kCell, kCell)));
    }
  }
  return io::fromMat(sheet);
}

}  // namespace

void writeFaceFigures(const std::string& folder) {
  const io::FolderLock lock(folder);  // made if missing, as every command's output folder
  const std::unique_ptr<gpu::Context> context = makeContext();
  const face::FaceMesh& mesh = face::genericFace();
  render::Renderer renderer(*context);
  renderer.setMesh(mesh);
  renderer.setTexture(face::generateSkinTexture(mesh));
  const std::filesystem::path dir(folder);
  io::saveColor((dir / "fitting_points.png").string(), fittingPoints(renderer, mesh));
  io::saveColor((dir / "expressions.png").string(), expressionSheet(renderer, mesh, face::genericAuBasis()));
  std::printf("%s: fitting_points.png, expressions.png\n", folder.c_str());
}

}  // namespace facsimile::app
