#include "motion/skin_patches.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "motion/affine_map.h"
#include "motion/region_pixels.h"

namespace facsimile::motion {

namespace {

Point centreOf(const std::vector<Point>& points) {
  Point c{0.0, 0.0};
  for (const Point& p : points) c.x += p.x / points.size(), c.y += p.y / points.size();
  return c;
}

FeatureWindow windowAt(Point centre, double width, double height, int reach) {
  const int columns = std::max(6, static_cast<int>(std::lround(width)));
  const int rows = std::max(6, static_cast<int>(std::lround(height)));
  return FeatureWindow({centre.x - 0.5 * (columns - 1), centre.y - 0.5 * (rows - 1)}, columns, rows, reach);
}

// The vertex of the parabola through (-1, a), (0, b), (1, c): the peak's sub-pixel
// place, within half a pixel of the middle.
double peakOffset(double a, double b, double c) {
  const double curvature = a - 2.0 * b + c;
  return curvature < -1e-12 ? std::clamp(0.5 * (a - c) / curvature, -0.5, 0.5) : 0.0;
}

}  // namespace

SkinPatches::SkinPatches(const FaceRegions& initial) : faceAtStart_(initial[RegionId::Face]) {
  if (faceAtStart_.size() != 4) throw Error("SkinPatches: the face needs 4 corners");
  const Point left = centreOf(initial[RegionId::EyeLeft]), right = centreOf(initial[RegionId::EyeRight]);
  const double d = std::max(1.0, std::hypot(left.x - right.x, left.y - right.y));
  const Bounds mouth = boundsOf(initial[RegionId::Mouth]), face = boundsOf(faceAtStart_);
  const Point eyes{0.5 * (left.x + right.x), 0.5 * (left.y + right.y)};
  const double v = std::max(1.0, 0.5 * (mouth.minY + mouth.maxY) - eyes.y);
  const int reach = std::max(FeatureWindow::kSearch, static_cast<int>(std::ceil(kReachShare * face.height())));
  // The subject's left eye is on the image's right: "outward" is away from the midline.
  const auto outward = [&](const Point& eye) { return eye.x >= eyes.x ? 1.0 : -1.0; };
  for (const Point& eye : {left, right})
    windows_.push_back(windowAt({eye.x + outward(eye) * 0.1 * d, eye.y + 0.45 * v}, 0.30 * d, 0.22 * d, reach));
  for (const Point& eye : {left, right})
    windows_.push_back(windowAt({eyes.x + outward(eye) * 0.1 * d, eyes.y + 0.62 * v}, 0.2 * d, 0.2 * d, reach));
  // The chin drops with the jaw, by up to 0.15 of the face's height (AU27).
  const int jawReach = static_cast<int>(std::ceil(kChinReachShare * face.height()));
  windows_.push_back(windowAt({eyes.x, mouth.maxY + 0.65 * (face.maxY - mouth.maxY)}, 0.3 * d, 0.2 * d, jawReach));
  for (RegionId id : {RegionId::EyeLeft, RegionId::EyeRight}) {
    const Bounds eye = boundsOf(initial[id]);
    windows_.push_back(
        windowAt({0.5 * (eye.minX + eye.maxX), eye.minY + 0.8 * eye.height()}, 0.5 * eye.width(), 0.3 * eye.height(), reach));
  }
  for (RegionId id : {RegionId::EyeLeft, RegionId::EyeRight}) {
    const Bounds eye = boundsOf(initial[id]);
    windows_.push_back(windowAt({0.5 * (eye.minX + eye.maxX), 0.5 * (eye.minY + eye.maxY)}, eye.width(), eye.height(),
                                reach));
  }
  windows_.push_back(windowAt({eyes.x, mouth.minY - 0.1 * d}, 0.25 * d, 0.12 * d, reach));
}

void SkinPatches::learn(const ImageF& image, const std::vector<Point>& face) {
  const AffineMap toNow = fitAffineMap(faceAtStart_, face);
  for (FeatureWindow& w : windows_) w.learn(image, toNow);
}

void SkinPatches::finishLearning() {
  for (FeatureWindow& w : windows_) w.finishLearning();
  learnt_ = true;
}

Point SkinPatches::found(SkinPatch p, const Look& look, const AffineMap& toNow) const {
  const Point c = centreAtStart(p);
  return toNow({c.x + look.shift.x, c.y + look.shift.y});
}

std::array<SkinPatches::Look, kSkinPatchCount> SkinPatches::look(const ImageF& image,
                                                                 const std::vector<Point>& face) const {
  std::array<Look, kSkinPatchCount> out{};
  if (!learnt_) return out;
  const AffineMap toNow = fitAffineMap(faceAtStart_, face);
  for (int p = 0; p < kSkinPatchCount; ++p) {
    const FeatureWindow& w = windows_[p];
    const int reach = w.reach(), cols = w.columns(), rows = w.rows();
    std::vector<float> samples = w.samples(image, toNow);
    const cv::Mat area(rows + 2 * reach, cols + 2 * reach, CV_32F, samples.data());
    std::vector<float> neutral = w.neutralTemplate();
    const cv::Mat templ(rows, cols, CV_32F, neutral.data());
    cv::Mat scores;
    cv::matchTemplate(area, templ, scores, cv::TM_CCOEFF_NORMED);
    cv::Point best;
    double top = 0.0;
    cv::minMaxLoc(scores, nullptr, &top, nullptr, &best);
    const auto at = [&](int x, int y) { return static_cast<double>(scores.at<float>(y, x)); };
    double dx = best.x - reach, dy = best.y - reach;
    if (best.x > 0 && best.x < scores.cols - 1) dx += peakOffset(at(best.x - 1, best.y), top, at(best.x + 1, best.y));
    if (best.y > 0 && best.y < scores.rows - 1) dy += peakOffset(at(best.x, best.y - 1), top, at(best.x, best.y + 1));
    out[p] = {{dx, dy}, top};
  }
  return out;
}

}  // namespace facsimile::motion
