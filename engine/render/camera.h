// Camera — an orbiting perspective camera around a target point: yaw and pitch in
// degrees, a distance, a vertical field of view. Face units, y up (face/face_mesh.h).
//
// yaw 0, pitch 0 looks at the face from the front (the camera on +z); positive yaw
// moves the camera towards +x (the viewer's right, the subject's left), positive
// pitch moves it up, so the face is seen from above.
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <span>

namespace facsimile::render {

struct Camera {
  float yaw = 0.0f;    // degrees
  float pitch = 0.0f;  // degrees, kept within ±kMaxPitch
  float distance = 4.6f;
  glm::vec3 target{0.0f};
  float fovY = 30.0f;  // degrees

  static constexpr float kMaxPitch = 89.0f;
  static constexpr float kMinDistance = 0.05f;

  // The default framing of a set of points (a face): aimed at the centre of their
  // bounding box, far enough back that the box's bounding sphere fits the frame at
  // this aspect (width / height), with a small margin.
  static Camera framing(std::span<const glm::vec3> points, float aspect = 1.0f);

  // Orbit by these degrees (pitch clamped) and zoom by a factor (distance /= factor).
  void orbit(float yawDegrees, float pitchDegrees);
  void zoom(float factor);

  [[nodiscard]] glm::vec3 eye() const;
  [[nodiscard]] glm::mat4 view() const;
  // Vulkan clip space: depth 0..1, y down in the framebuffer.
  [[nodiscard]] glm::mat4 projection(float aspect) const;
  // A light from the viewer's upper left, so whatever is seen is lit.
  [[nodiscard]] glm::vec3 lightDirection() const;
};

}  // namespace facsimile::render
