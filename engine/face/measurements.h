// The basic measurements of the face's state (paper §3.2, DESIGN §4) on any deformed
// positions of the generic face: EYE_LID, EYE_HEIGHT and BROW_HEIGHT per eye; the
// mouth's widths SX, heights SY and depths SZ against the upper lip L1 and the
// lower lip L2 (L1 = upper_lip_inner, L2 = lower_lip_inner, the lips' opening
// midpoints). All are taken in the face's own frame, from points no expression
// moves (temples, hairline, nose bridge), so a head rotation leaves them unchanged.
#pragma once

#include <glm/vec3.hpp>

#include <span>

#include "face/face_mesh.h"

namespace facsimile::face {

struct EyeMeasurements {
  float eyeLid = 0;      // EYE_LID: upper lid margin above the eyeball centre
  float eyeHeight = 0;   // EYE_HEIGHT: upper lid margin above the lower one (0 = closed)
  float browHeight = 0;  // BROW_HEIGHT: brow middle above the eyeball centre
};

struct FaceMeasurements {
  EyeMeasurements left, right;  // subject's left (+x) and right
  float sx = 0;                 // SX: mouth width, corner to corner
  float sxLeft = 0, sxRight = 0;  // each corner's distance from the L1-L2 midline
  float sy = 0;                 // SY: the opening, L1 above L2
  float syUpper = 0;            // L1 above the line through the corners
  float syLower = 0;            // L2 below that line
  float cornerLeft = 0, cornerRight = 0;  // each corner above the L1-L2 midpoint
  float sz = 0;                 // SZ: the lips' middle (L1, L2 mean) in front of the corners
  float szUpper = 0, szLower = 0;  // L1 and L2 each in front of the corners
};

// `positions` must be a deformation of `mesh` (same vertices; mesh names the points).
FaceMeasurements measure(const FaceMesh& mesh, std::span<const glm::vec3> positions);

}  // namespace facsimile::face
