#include "motion/brow_finder.h"

#include <algorithm>
#include <cmath>

namespace facsimile::motion {

namespace {

// The search, in the face's height: from kReach over the eye's top edge down to
// kClearance over it (the lid's crease and lashes stay out); a brow's thickness.
constexpr double kReach = 0.2, kClearance = 0.01, kThickness = 0.03;
// The brow's middle columns: this share of its outline's width round its centre
// (its tail thins into the temple, its head into the glabella).
constexpr double kMiddle = 0.6;
constexpr double kMinDepth = 3.0;

}  // namespace

std::optional<double> findBrowRow(const cv::Mat& grey, const std::vector<Point>& brow, const std::vector<Point>& eye,
                                  double faceHeight) {
  if (grey.empty() || grey.type() != CV_8UC1 || brow.empty() || eye.empty() || !(faceHeight > 0.0)) return {};
  const Bounds b = boundsOf(brow), e = boundsOf(eye);
  const double centre = 0.5 * (b.minX + b.maxX), half = 0.5 * kMiddle * (b.maxX - b.minX);
  const int x0 = std::max(0, static_cast<int>(std::lround(centre - half)));
  const int x1 = std::min(grey.cols - 1, static_cast<int>(std::lround(centre + half)));
  const int k = std::max(1, static_cast<int>(std::lround(kThickness * faceHeight)));
  const int top = static_cast<int>(std::lround(e.minY - kReach * faceHeight));
  const int bottom = static_cast<int>(std::lround(e.minY - kClearance * faceHeight));
  if (x1 - x0 < 2 || top - k < 0 || bottom + k >= grey.rows || bottom <= top) return {};
  // The rows' mean grey over the middle columns, from a thickness above the search
  // to one below it.
  std::vector<double> mean(static_cast<size_t>(bottom - top + 1 + 2 * k), 0.0);
  for (int y = top - k; y <= bottom + k; ++y) {
    double sum = 0.0;
    for (int x = x0; x <= x1; ++x) sum += grey.at<uchar>(y, x);
    mean[static_cast<size_t>(y - top + k)] = sum / (x1 - x0 + 1);
  }
  int best = -1;
  double depth = 0.0;
  for (int y = top; y <= bottom; ++y) {
    const size_t i = static_cast<size_t>(y - top + k);
    const double valley = std::min(mean[i - k], mean[i + k]) - mean[i];
    if (valley > depth) depth = valley, best = y;
  }
  if (best < 0 || depth < kMinDepth) return {};
  return static_cast<double>(best);
}

std::vector<Point> browOnRow(const std::vector<Point>& brow, double row) {
  const Bounds b = boundsOf(brow);
  const double dy = row - 0.5 * (b.minY + b.maxY);
  std::vector<Point> out = brow;
  for (Point& p : out) p.y += dy;
  return out;
}

}  // namespace facsimile::motion
