#include "app/view/video_overlay.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "track/region_overlay.h"
#include "flow/flow_color.h"
#include "io/mat_convert.h"

namespace facsimile::app::view {

namespace {

// Arrows on a grid of the frame, drawn on the scaled picture (sx, sy: its scale).
void drawArrows(cv::Mat& picture, const ImageF& flow, const OverlayOptions& options, double sx, double sy) {
  const int step = std::max(4, options.arrowSpacing);
  for (int y = step / 2; y < flow.height; y += step)
    for (int x = step / 2; x < flow.width; x += step) {
      const float u = flow.at(x, y, 0), v = flow.at(x, y, 1);
      if (!std::isfinite(u) || !std::isfinite(v) || std::hypot(u, v) < 0.05f) continue;
      const cv::Point2d from((x + 0.5) * sx - 0.5, (y + 0.5) * sy - 0.5);
      const cv::Point2d to = from + cv::Point2d(u * sx, v * sy) * options.arrowGain;
      cv::arrowedLine(picture, from, to, {40, 230, 255}, 1, cv::LINE_AA, 0, 0.3);
    }
}

}  // namespace

void drawVideoPanel(const cv::Mat& colour, const flow::FlowField* flow, const motion::FaceRegions* regions,
                    const OverlayOptions& options, int width, int height, ImageRGBA& out) {
  const bool haveFlow = flow && !flow->flow.empty();
  cv::Mat picture = colour;
  if (haveFlow && options.flow == FlowOverlay::Colour) {
    const cv::Mat coded = io::toMat8(flow::flowToColor(flow->flow, options.flowScale));
    // Half and half: the face stays visible under the colours.
    cv::addWeighted(colour, 0.5, coded, 0.5, 0.0, picture);
  }
  cv::Mat scaled;
  const bool shrinking = width < picture.cols || height < picture.rows;
  cv::resize(picture, scaled, {width, height}, 0, 0, shrinking ? cv::INTER_AREA : cv::INTER_LINEAR);
  // Lines are drawn at the panel's resolution, so they stay one pixel wide and sharp
  // (pixel centres map to pixel centres).
  const double sx = static_cast<double>(width) / colour.cols, sy = static_cast<double>(height) / colour.rows;
  if (haveFlow && options.flow == FlowOverlay::Arrows) drawArrows(scaled, flow->flow, options, sx, sy);
  if (regions && options.regions)
    for (motion::RegionId id : motion::kRegions) {
      std::vector<cv::Point> points;
      for (const motion::Point& p : (*regions)[id])
        points.emplace_back(cvRound((p.x + 0.5) * sx - 0.5), cvRound((p.y + 0.5) * sy - 0.5));
      cv::polylines(scaled, points, true, track::regionColour(id), 1, cv::LINE_AA);
    }
  if (out.width != width || out.height != height) out = ImageRGBA(width, height);
  cv::Mat rgba(height, width, CV_8UC4, out.data.data());
  cv::cvtColor(scaled, rgba, cv::COLOR_BGR2RGBA);
}

}  // namespace facsimile::app::view
