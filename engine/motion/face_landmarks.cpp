#include "motion/face_landmarks.h"

#include <dlib/image_processing/shape_predictor.h>
#include <dlib/opencv/cv_image.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace facsimile::motion {

namespace {

// The crop round the square that the predictor sees: its features sample pixels a
// little outside the square (the jaw, the brows' ends).
constexpr double kCropMargin = 0.25;

Point meanOf(const Landmarks& p, int from, int to) {
  Point m{0.0, 0.0};
  for (int i = from; i < to; ++i) m.x += p[i].x, m.y += p[i].y;
  return {m.x / (to - from), m.y / (to - from)};
}

double distance(const Point& a, const Point& b) { return std::hypot(a.x - b.x, a.y - b.y); }

}  // namespace

LandmarkDetector::LandmarkDetector(const std::string& modelPath) : predictor_(std::make_unique<dlib::shape_predictor>()) {
  std::ifstream in(modelPath, std::ios::binary);
  if (!in) throw InputError("cannot open the landmark model '" + modelPath + "' (Debian package libdlib-data)");
  try {
    dlib::deserialize(*predictor_, in);
  } catch (const std::exception& e) {
    throw InputError("the landmark model '" + modelPath + "' is not a dlib shape predictor: " + e.what());
  }
  if (predictor_->num_parts() != 68)
    throw InputError("the landmark model '" + modelPath + "' has " + std::to_string(predictor_->num_parts()) +
                     " points, not the 68 of iBUG 300-W");
}

LandmarkDetector::~LandmarkDetector() = default;
LandmarkDetector::LandmarkDetector(LandmarkDetector&&) noexcept = default;
LandmarkDetector& LandmarkDetector::operator=(LandmarkDetector&&) noexcept = default;

Landmarks LandmarkDetector::locate(const ImageF& image, const FaceSquare& square) const {
  if (image.channels != 1 || image.empty()) throw Error("LandmarkDetector: needs a one-channel image");
  if (!(square.side > 1.0) || !std::isfinite(square.centre.x) || !std::isfinite(square.centre.y))
    throw Error("LandmarkDetector: an empty face square");
  // The part of the image round the square, enlarged where the face is small.
  const double half = 0.5 * square.side * (1.0 + 2.0 * kCropMargin);
  const int x0 = std::clamp(static_cast<int>(std::floor(square.centre.x - half)), 0, image.width - 1);
  const int y0 = std::clamp(static_cast<int>(std::floor(square.centre.y - half)), 0, image.height - 1);
  const int x1 = std::clamp(static_cast<int>(std::ceil(square.centre.x + half)), x0 + 1, image.width);
  const int y1 = std::clamp(static_cast<int>(std::ceil(square.centre.y + half)), y0 + 1, image.height);
  const cv::Mat whole(image.height, image.width, CV_32F, const_cast<float*>(image.data.data()));
  const double enlarge = std::max(1.0, kDetailSide / square.side);
  const cv::Rect part(x0, y0, x1 - x0, y1 - y0);
  cv::Mat crop;
  if (enlarge > 1.0)
    cv::resize(whole(part), crop, cv::Size(), enlarge, enlarge, cv::INTER_LINEAR);
  else
    crop = whole(part).clone();
  // The crop's pixel centres onto the image's, per axis as cv::resize rounded the
  // crop's size: its pixel c shows the image at x0 + (c + 0.5) / sx - 0.5. The
  // predictor's landmarks are whole pixels of the crop.
  const double sx = static_cast<double>(crop.cols) / part.width, sy = static_cast<double>(crop.rows) / part.height;
  const auto toCrop = [&](double x, double y) {
    return dlib::point(std::lround((x - x0 + 0.5) * sx - 0.5), std::lround((y - y0 + 0.5) * sy - 0.5));
  };
  const double h = 0.5 * square.side;
  const dlib::rectangle box(toCrop(square.centre.x - h, square.centre.y - h),
                            toCrop(square.centre.x + h, square.centre.y + h));
  const dlib::cv_image<float> view(crop);
  const dlib::full_object_detection shape = (*predictor_)(view, box);
  Landmarks out;
  for (size_t i = 0; i < out.size(); ++i) {
    const dlib::point p = shape.part(static_cast<unsigned long>(i));
    out[i] = {x0 + (static_cast<double>(p.x()) + 0.5) / sx - 0.5, y0 + (static_cast<double>(p.y()) + 0.5) / sy - 0.5};
  }
  return out;
}

Landmarks LandmarkDetector::locateFromRough(const ImageF& image, const FaceSquare& rough) const {
  return locate(image, squareAround(locate(image, rough)));
}

FaceSquare squareAround(const Landmarks& points) {
  const Point inner = meanOf(points, 17, 68);
  const double eyesToMouth = distance(meanOf(points, 36, 48), meanOf(points, 48, 68));
  return {inner, 2.3 * eyesToMouth};
}

FaceSquare squareOfQuad(const std::vector<Point>& quad) {
  const Bounds b = boundsOf(quad);
  return {{0.5 * (b.minX + b.maxX), 0.5 * (b.minY + b.maxY)}, std::max(b.width(), b.height())};
}

bool onFace(const FaceSquare& s, const FaceSquare& face) {
  return s.side > 0.5 * face.side && s.side < 2.0 * face.side &&
         distance(s.centre, face.centre) < 0.5 * face.side;
}

double eyeAspect(const Landmarks& p, int e) {
  const int o = e == 0 ? 42 : 36;  // the corners at o and o + 3, the upper lid o + 1, o + 2, the lower o + 5, o + 4
  const double corners = distance(p[o], p[o + 3]);
  if (corners <= 1e-9) return 0.0;
  return (distance(p[o + 1], p[o + 5]) + distance(p[o + 2], p[o + 4])) / (2.0 * corners);
}

double eyesDistance(const Landmarks& p) { return distance(meanOf(p, 36, 42), meanOf(p, 42, 48)); }

namespace {

// The mean height of points `ids` up from the eye line (image y grows downwards), in
// eyes' distances; 0 where the eyes coincide.
double heightOverEyes(const Landmarks& p, std::initializer_list<int> ids) {
  const Point right = meanOf(p, 36, 42), left = meanOf(p, 42, 48);
  const double eyes = distance(left, right);
  if (eyes <= 1e-9) return 0.0;
  const Point along{(left.x - right.x) / eyes, (left.y - right.y) / eyes};
  const Point middle{0.5 * (left.x + right.x), 0.5 * (left.y + right.y)};
  double sum = 0.0;
  for (int i : ids) sum += -(-(p[i].x - middle.x) * along.y + (p[i].y - middle.y) * along.x);
  return sum / static_cast<double>(ids.size()) / eyes;
}

}  // namespace

BrowHeights browHeights(const Landmarks& p) {
  return {heightOverEyes(p, {20, 21, 22, 23}), heightOverEyes(p, {17, 18, 25, 26}),
          heightOverEyes(p, {17, 18, 19, 20, 21, 22, 23, 24, 25, 26})};
}

std::array<BrowHeights, 2> browHeightsBySide(const Landmarks& p) {
  return {BrowHeights{heightOverEyes(p, {22, 23}), heightOverEyes(p, {25, 26}), heightOverEyes(p, {22, 23, 24, 25, 26})},
          BrowHeights{heightOverEyes(p, {20, 21}), heightOverEyes(p, {17, 18}), heightOverEyes(p, {17, 18, 19, 20, 21})}};
}

double mouthOverEyes(const Landmarks& p) {
  const double eyes = eyesDistance(p);
  return eyes > 1e-9 ? distance(p[48], p[54]) / eyes : 0.0;
}

}  // namespace facsimile::motion
