#include "track/region_overlay.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "io/image_reduce.h"

namespace facsimile::track {

namespace {

void drawRegions(const motion::FaceRegions* regions, const motion::Landmarks* landmarks, int frame, cv::Mat& out) {
  if (regions)
    for (motion::RegionId id : motion::kRegions) {
      std::vector<cv::Point> points;
      for (const motion::Point& p : (*regions)[id]) points.emplace_back(cvRound(p.x), cvRound(p.y));
      cv::polylines(out, points, true, regionColour(id), 1, cv::LINE_AA);
    }
  if (landmarks)
    for (const motion::Point& p : *landmarks) cv::circle(out, {cvRound(p.x), cvRound(p.y)}, 1, kLandmarkColour, -1, cv::LINE_AA);
  cv::putText(out, std::to_string(frame), {6, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {255, 255, 255}, 1, cv::LINE_AA);
}

}  // namespace

cv::Scalar regionColour(motion::RegionId id) {
  using motion::RegionId;
  if (id == RegionId::Face) return {60, 220, 60};
  if (id == RegionId::EyeLeft || id == RegionId::EyeRight) return {240, 160, 40};
  if (id == RegionId::BrowLeft || id == RegionId::BrowRight) return {40, 220, 240};
  return {60, 60, 240};
}

cv::Size reducedSize(cv::Size frame, int maxHeight) {
  if (frame.height <= maxHeight) return frame;
  const long width = std::lround(static_cast<double>(frame.width) * maxHeight / frame.height);
  return {std::max(2, static_cast<int>(width) & ~1), maxHeight};
}

motion::FaceRegions regionsAt(const motion::FaceRegions& regions, cv::Size from, cv::Size to) {
  const double sx = static_cast<double>(to.width) / from.width, sy = static_cast<double>(to.height) / from.height;
  motion::FaceRegions scaled = regions;
  for (auto& outline : scaled.outlines)
    for (motion::Point& p : outline) p = {(p.x + 0.5) * sx - 0.5, (p.y + 0.5) * sy - 0.5};
  return scaled;
}

motion::Landmarks landmarksAt(const motion::Landmarks& points, cv::Size from, cv::Size to) {
  const double sx = static_cast<double>(to.width) / from.width, sy = static_cast<double>(to.height) / from.height;
  motion::Landmarks scaled = points;
  for (motion::Point& p : scaled) p = {(p.x + 0.5) * sx - 0.5, (p.y + 0.5) * sy - 0.5};
  return scaled;
}

void drawRegionOverlay(const cv::Mat& colour, const motion::FaceRegions* regions, int frame, cv::Mat& out,
                       const motion::Landmarks* landmarks) {
  colour.copyTo(out);
  drawRegions(regions, landmarks, frame, out);
}

void drawReducedOverlay(const cv::Mat& colour, const motion::FaceRegions* regions, int frame, cv::Mat& out,
                        cv::Mat& scratch, const motion::Landmarks* landmarks) {
  if (out.size() == colour.size()) {
    drawRegionOverlay(colour, regions, frame, out, landmarks);
    return;
  }
  if (out.empty() || out.type() != CV_8UC3 || out.cols > colour.cols || out.rows > colour.rows)
    throw Error("drawReducedOverlay: expected an 8-bit BGR picture no larger than the input");
  io::reduceImage(colour, out, out.size(), scratch);
  drawOverlayShapes(regions, landmarks, colour.size(), frame, out);
}

void drawOverlayShapes(const motion::FaceRegions* regions, const motion::Landmarks* landmarks, cv::Size from,
                       int frame, cv::Mat& out) {
  if (from == out.size()) {
    drawRegions(regions, landmarks, frame, out);
    return;
  }
  std::optional<motion::FaceRegions> scaled;
  std::optional<motion::Landmarks> dots;
  if (regions) scaled = regionsAt(*regions, from, out.size());
  if (landmarks) dots = landmarksAt(*landmarks, from, out.size());
  drawRegions(scaled ? &*scaled : nullptr, dots ? &*dots : nullptr, frame, out);
}

}  // namespace facsimile::track
