#include "fit/detect_points.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "core/error.h"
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
  const Affine2 map = fitAffine(modelAnchors(generic), imageAnchors(detection, out.eyesFound, out.mouthFound));
  for (int i = 0; i < face::kFittingPointCount; ++i) {
    const glm::dvec2 p = map.apply(modelPoint(generic, face::kFittingPoints[i]));
    out.points[i] = {static_cast<float>(p.x), static_cast<float>(p.y)};
  }
  return out;
}

}  // namespace facsimile::fit
