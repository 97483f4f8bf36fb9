#include "fit/detect_points.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "face/feature_points.h"
#include "fit/photo_fit.h"
#include "motion/face_detector.h"

namespace facsimile::fit {

namespace {

glm::dvec2 centre(const std::vector<motion::Point>& outline) {
  double minX = outline[0].x, maxX = minX, minY = outline[0].y, maxY = minY;
  for (const motion::Point& p : outline) {
    minX = std::min(minX, p.x), maxX = std::max(maxX, p.x);
    minY = std::min(minY, p.y), maxY = std::max(maxY, p.y);
  }
  return {0.5 * (minX + maxX), 0.5 * (minY + maxY)};
}

glm::dvec2 modelPoint(const face::FaceMesh& m, std::string_view name) {
  const glm::vec3& p = m.point(name);
  return {p.x, p.y};
}

// Eye centres and the mouth centre (between its corners) in face units.
std::vector<glm::dvec2> modelAnchors(const face::FaceMesh& m) {
  auto eye = [&](const std::string& side) {
    return 0.5 * (modelPoint(m, "eye_" + side + "_inner") + modelPoint(m, "eye_" + side + "_outer"));
  };
  return {eye("right"), eye("left"), 0.5 * (modelPoint(m, "mouth_right_corner") + modelPoint(m, "mouth_left_corner"))};
}

// The cascades' eyes and mouth, or the face box's proportions (motion/anthropometric.h)
// when they make an implausible triangle: eyes 0.25-0.65 of the box apart and level
// within a tenth of it, the mouth between them and 0.25-0.6 of the box below.
std::vector<glm::dvec2> imageAnchors(const motion::Detection& d, bool& eyesUsed, bool& mouthUsed) {
  const double x = d.face.x, y = d.face.y, w = d.face.width, h = d.face.height;
  glm::dvec2 right = centre(d.regions[motion::RegionId::EyeRight]);
  glm::dvec2 left = centre(d.regions[motion::RegionId::EyeLeft]);
  glm::dvec2 mouth = centre(d.regions[motion::RegionId::Mouth]);
  eyesUsed = d.eyesFound;
  mouthUsed = d.mouthFound;
  const double apart = left.x - right.x;
  if (eyesUsed && (apart < 0.25 * w || apart > 0.65 * w || std::abs(left.y - right.y) > 0.1 * h)) {
    right = {x + 0.30 * w, y + 0.40 * h};
    left = {x + 0.70 * w, y + 0.40 * h};
    eyesUsed = false;
  }
  const double below = mouth.y - 0.5 * (left.y + right.y);
  if (mouthUsed && (below < 0.25 * h || below > 0.6 * h || mouth.x < right.x || mouth.x > left.x)) {
    mouth = {x + 0.50 * w, y + 0.78 * h};
    mouthUsed = false;
  }
  return {right, left, mouth};
}

}  // namespace

void fitUpperLids(const ImageRGBA& photo, FittingPoints& points) {
  if (photo.empty()) return;
  const cv::Mat rgba(photo.height, photo.width, CV_8UC4, const_cast<uint8_t*>(photo.data.data()));
  cv::Mat grey;
  cv::cvtColor(rgba, grey, cv::COLOR_RGBA2GRAY);
  for (const char* side : {"right", "left"}) {
    const std::string eye = std::string("eye_") + side;
    glm::vec2& top = points[fittingIndex(eye + "_top")];
    const glm::vec2 bottom = points[fittingIndex(eye + "_bottom")];
    const glm::vec2 inner = points[fittingIndex(eye + "_inner")], outer = points[fittingIndex(eye + "_outer")];
    const double opening = bottom.y - top.y;  // image y down
    if (opening < 2.0) continue;
    const double centreX = 0.5 * (inner.x + outer.x), third = std::abs(outer.x - inner.x) / 6.0;
    const int x0 = static_cast<int>(std::floor(centreX - third)), x1 = static_cast<int>(std::ceil(centreX + third));
    const double from = top.y - 0.8 * opening, to = bottom.y + 0.8 * opening;
    const int y0 = static_cast<int>(std::floor(from)), y1 = static_cast<int>(std::ceil(to));
    if (x0 < 0 || y0 < 0 || x1 >= grey.cols || y1 >= grey.rows || x1 <= x0 || y1 - y0 < 6) continue;
    // Each row's mean over the eye's middle third.
    cv::Mat means;  // a column: one per row
    cv::reduce(grey(cv::Range(y0, y1 + 1), cv::Range(x0, x1 + 1)), means, 1, cv::REDUCE_AVG, CV_64F);
    const std::vector<double> rows(means.begin<double>(), means.end<double>());
    // The darkest row near the carried eye's middle, and the skin: the brightest row
    // above it.
    const double middle = 0.5 * (top.y + bottom.y) - y0;
    int darkest = -1;
    for (int r = 0; r < static_cast<int>(rows.size()); ++r)
      if (std::abs(r - middle) <= 0.5 * opening && (darkest < 0 || rows[r] < rows[darkest])) darkest = r;
    if (darkest < 0) continue;
    const double skin = *std::max_element(rows.begin(), rows.begin() + darkest + 1);
    const double half = 0.5 * (skin + rows[darkest]);
    if (skin - rows[darkest] < 10.0) continue;  // no band to speak of
    int up = darkest;
    while (up > 0 && rows[up - 1] < half) --up;
    if (up == 0) continue;  // the band runs off the rows
    // The crossing, between the band's first dark row and the bright one above.
    const double upper = y0 + up - (half - rows[up]) / (rows[up - 1] - rows[up]);
    const double corners = 0.5 * (inner.y + outer.y);
    if (std::abs(upper - top.y) > 0.5 * opening || bottom.y - upper < 0.35 * opening ||
        upper > corners - 0.15 * opening)
      continue;
    top.y = static_cast<float>(upper);
  }
}

DetectedPoints detectFittingPoints(const ImageRGBA& photo, const face::FaceMesh& generic, const std::string& photoName) {
  if (photo.empty()) throw InputError("'" + photoName + "': the photo is empty");
  const cv::Mat rgba(photo.height, photo.width, CV_8UC4, const_cast<uint8_t*>(photo.data.data()));
  cv::Mat bgr;
  cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
  motion::FaceDetector detector;
  motion::Detection detection;
  if (!detector.detect(bgr, detection)) throw InputError("'" + photoName + "': no face found; give its points with --points F.pts");

  DetectedPoints out;
  out.faceX = detection.face.x, out.faceY = detection.face.y;
  out.faceWidth = detection.face.width, out.faceHeight = detection.face.height;
  // A portrait's face, not a face somewhere in a scene: OpenCV's messi5.jpg (a player
  // among a crowd, his face 37 px of a 548x342 photo) was fitted and textured with
  // shirt and crowd, and neither its eyes nor its mouth were found in the face box.
  if (detection.face.width < kSmallestPortraitFace)
    throw InputError("'" + photoName + "': the face found is " + std::to_string(detection.face.width) +
                     " px wide, too small to fit and texture (" + std::to_string(kSmallestPortraitFace) +
                     " px or more): give a closer frontal portrait, or its points with --points F.pts");
  const Affine2 map = fitAffine(modelAnchors(generic), imageAnchors(detection, out.eyesFound, out.mouthFound));
  if (!out.eyesFound && !out.mouthFound)
    throw InputError("'" + photoName + "': neither eyes nor a mouth found in the face at (" +
                     std::to_string(detection.face.x) + ", " + std::to_string(detection.face.y) +
                     "): not a frontal face? give its points with --points F.pts");
  for (int i = 0; i < face::kFittingPointCount; ++i) {
    const glm::dvec2 p = map.apply(modelPoint(generic, face::kFittingPoints[i]));
    out.points[i] = {static_cast<float>(p.x), static_cast<float>(p.y)};
  }
  fitUpperLids(photo, out.points);
  return out;
}

}  // namespace facsimile::fit
