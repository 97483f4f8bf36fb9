#include "track/region_overlay.h"

#include <string>
#include <vector>
#include <opencv2/imgproc.hpp>

namespace facsimile::track {

cv::Scalar regionColour(motion::RegionId id) {
  using motion::RegionId;
  if (id == RegionId::Face) return {60, 220, 60};
  if (id == RegionId::EyeLeft || id == RegionId::EyeRight) return {240, 160, 40};
  if (id == RegionId::BrowLeft || id == RegionId::BrowRight) return {40, 220, 240};
  return {60, 60, 240};
}

void drawRegionOverlay(const cv::Mat& colour, const motion::FaceRegions* regions, int frame, cv::Mat& out) {
  colour.copyTo(out);
  if (regions)
    for (motion::RegionId id : motion::kRegions) {
      std::vector<cv::Point> points;
      for (const motion::Point& p : (*regions)[id]) points.emplace_back(cvRound(p.x), cvRound(p.y));
      cv::polylines(out, points, true, regionColour(id), 1, cv::LINE_AA);
    }
  cv::putText(out, std::to_string(frame), {6, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {255, 255, 255}, 1, cv::LINE_AA);
}

}  // namespace facsimile::track
