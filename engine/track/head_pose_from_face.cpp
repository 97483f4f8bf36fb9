#include "track/head_pose_from_face.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/constants.hpp>
#include <glm/mat3x3.hpp>

namespace facsimile::track {

namespace {

double length(const motion::Point& a, const motion::Point& b) { return std::hypot(b.x - a.x, b.y - a.y); }

struct QuadShape {
  double left = 0, right = 0, top = 0, bottom = 0;  // edge lengths
  double angle = 0;                                 // of the left-to-right direction, image radians (y down)
  [[nodiscard]] bool degenerate() const { return std::min({left, right, top, bottom}) < 1.0; }
};

QuadShape shape(const std::vector<motion::Point>& q) {
  QuadShape s;
  if (q.size() != 4) return s;
  s.top = length(q[0], q[1]);
  s.right = length(q[1], q[2]);
  s.bottom = length(q[3], q[2]);
  s.left = length(q[0], q[3]);
  const double dx = (q[1].x - q[0].x) + (q[2].x - q[3].x), dy = (q[1].y - q[0].y) + (q[2].y - q[3].y);
  s.angle = std::atan2(dy, dx);
  return s;
}

// sin θ of a turn that makes the far edge `ratio` times the near one's length, for a
// face k = distance / width (see the header): s = 2k(1 - r)/(1 + r), as an angle.
double turn(double ratio, double k) {
  const double s = 2.0 * k * (1.0 - ratio) / (1.0 + ratio);
  return std::asin(std::clamp(s, -1.0, 1.0));
}

}  // namespace

double assumedFocalPixels(int width) { return std::max(1, width); }

face::HeadPose headPoseFromFaceQuad(const std::vector<motion::Point>& first, const std::vector<motion::Point>& current,
                                    double focalPixels) {
  const QuadShape a = shape(first), b = shape(current);
  if (a.degenerate() || b.degenerate() || !(focalPixels > 0.0)) return {};
  face::HeadPose pose;
  // Image angles grow clockwise (y down); the top of the head going to the image's
  // right (+x, the subject's left) is a clockwise turn, and that is +roll (AU55).
  double roll = b.angle - a.angle;
  roll = std::remainder(roll, 2.0 * glm::pi<double>());
  pose.roll = static_cast<float>(roll);
  // The face's size when frontal, at its current distance: heights do not shrink
  // under a yaw nor widths under a pitch (to first order), so each scales the other.
  const double heightScale = (b.left + b.right) / (a.left + a.right);
  const double widthScale = (b.top + b.bottom) / (a.top + a.bottom);
  const double width = 0.5 * (a.top + a.bottom) * heightScale, height = 0.5 * (a.left + a.right) * widthScale;
  // Yaw: turning to the subject's left (+yaw, AU51) takes the image-right edge away.
  const double sideRatio = (b.right / b.left) / (a.right / a.left);
  pose.yaw = static_cast<float>(turn(sideRatio, focalPixels / width));
  // Pitch: the head up (+pitch, AU53) brings the chin, the bottom edge, closer, so
  // the top edge is the far one: its ratio to the bottom's.
  const double endRatio = (b.top / b.bottom) / (a.top / a.bottom);
  pose.pitch = static_cast<float>(turn(endRatio, focalPixels / height));
  return pose;
}

void setHeadAus(const face::HeadPose& pose, face::AuIntensities& intensities) {
  const float unit = glm::radians(face::kHeadAngleDegrees);
  auto pair = [&](float angle, const char* positive, const char* negative) {
    const float v = std::min(1.0f, std::abs(angle) / unit);
    intensities[positive] = angle > 0.0f ? v : 0.0f;
    intensities[negative] = angle < 0.0f ? v : 0.0f;
  };
  pair(pose.yaw, "AU51", "AU52");
  pair(pose.pitch, "AU53", "AU54");
  pair(pose.roll, "AU55", "AU56");
}

glm::quat headRotation(const face::HeadPose& pose) {
  // applyHeadPose(p) = R (p - pivot) + pivot: R's columns are the images of the axes.
  glm::mat3 r;
  for (int axis = 0; axis < 3; ++axis) {
    glm::vec3 unit(0.0f);
    unit[axis] = 1.0f;
    r[axis] = face::applyHeadPose(pose, face::kNeckPivot + unit) - face::kNeckPivot;
  }
  return glm::normalize(glm::quat_cast(r));
}

}  // namespace facsimile::track
