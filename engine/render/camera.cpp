#include "render/camera.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/trigonometric.hpp>

namespace facsimile::render {

Camera Camera::framing(std::span<const glm::vec3> points, float aspect) {
  Camera camera;
  if (points.empty()) return camera;
  glm::vec3 lo = points[0], hi = points[0];
  for (const glm::vec3& p : points) lo = glm::min(lo, p), hi = glm::max(hi, p);
  camera.target = 0.5f * (lo + hi);
  const float radius = std::max(0.5f * glm::length(hi - lo), 1e-3f);
  // The narrower of the two fields of view has to hold the sphere.
  const float halfY = glm::radians(camera.fovY) * 0.5f;
  const float halfX = std::atan(std::tan(halfY) * std::max(aspect, 1e-3f));
  const float margin = 1.05f;
  camera.distance = margin * radius / std::sin(std::min(halfX, halfY));
  return camera;
}

void Camera::orbit(float yawDegrees, float pitchDegrees) {
  if (!std::isfinite(yawDegrees) || !std::isfinite(pitchDegrees)) return;  // a NaN would blank every frame after
  yaw = std::fmod(yaw + yawDegrees, 360.0f);
  pitch = std::clamp(pitch + pitchDegrees, -kMaxPitch, kMaxPitch);
}

void Camera::zoom(float factor) {
  if (factor > 0.0f && std::isfinite(factor)) distance = std::max(distance / factor, kMinDistance);
}

glm::vec3 Camera::eye() const {
  const float y = glm::radians(yaw), p = glm::radians(std::clamp(pitch, -kMaxPitch, kMaxPitch));
  return target + distance * glm::vec3(std::cos(p) * std::sin(y), std::sin(p), std::cos(p) * std::cos(y));
}

glm::mat4 Camera::view() const {
  return glm::lookAtRH(eye(), target, glm::vec3(0.0f, 1.0f, 0.0f));
}

glm::mat4 Camera::projection(float aspect) const {
  // Near and far follow the distance, so zooming keeps the face inside the depth range
  // and D32 precision where the face is.
  glm::mat4 m = glm::perspectiveRH_ZO(glm::radians(fovY), aspect, 0.05f * distance, 20.0f * distance);
  m[1][1] = -m[1][1];  // Vulkan's framebuffer y runs down
  return m;
}

glm::vec3 Camera::lightDirection() const {
  const glm::vec3 back = glm::normalize(eye() - target);  // towards the viewer
  const glm::vec3 right = glm::normalize(glm::cross(glm::vec3(0.0f, 1.0f, 0.0f), back));
  const glm::vec3 up = glm::cross(back, right);
  return glm::normalize(back + 0.45f * up - 0.35f * right);
}

}  // namespace facsimile::render
