#include "track/face_photo.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace facsimile::track {

cv::Mat facePhoto(const cv::Mat& colour, fit::FittingPoints& points) {
  float x0 = points[0].x, y0 = points[0].y, x1 = x0, y1 = y0;
  for (const glm::vec2& p : points) {
    x0 = std::min(x0, p.x), y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  }
  if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) return colour;
  const double margin = kPhotoMargin * std::max(x1 - x0, y1 - y0);
  const cv::Point from(static_cast<int>(std::floor(x0 - margin)), static_cast<int>(std::floor(y0 - margin)));
  const cv::Point to(static_cast<int>(std::ceil(x1 + margin)) + 1, static_cast<int>(std::ceil(y1 + margin)) + 1);
  const cv::Rect box = cv::Rect(from, to) & cv::Rect(0, 0, colour.cols, colour.rows);
  if (box.empty()) return colour;
  const double scale = std::min(1.0, static_cast<double>(kMaxPhotoSide) / std::max(box.width, box.height));
  cv::Mat photo;
  if (scale < 1.0) {
    const cv::Size size(std::max(1, static_cast<int>(std::lround(box.width * scale))),
                        std::max(1, static_cast<int>(std::lround(box.height * scale))));
    cv::resize(colour(box), photo, size, 0, 0, cv::INTER_AREA);
  } else {
    photo = colour(box);
  }
  // Pixel centres onto pixel centres (cv::resize's convention), per axis.
  const double sx = static_cast<double>(photo.cols) / box.width, sy = static_cast<double>(photo.rows) / box.height;
  for (glm::vec2& p : points)
    p = {static_cast<float>((p.x - box.x + 0.5) * sx - 0.5), static_cast<float>((p.y - box.y + 0.5) * sy - 0.5)};
  return photo;
}

}  // namespace facsimile::track
