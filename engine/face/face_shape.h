// The generic face's surface as a height field: z (towards the viewer) as a function
// of the frontal position (x, y), in face units (face/face_mesh.h). A smooth rounded
// face with forehead, eye sockets, brow ridges, cheekbones, a nose that stands out
// about 0.22 units at its tip, a muzzle round the mouth and a chin boss. Also the
// face's outline: a convex egg, an ellipse over the forehead joined at the temples to
// a super-ellipse round the jaw.
//
// The proportions follow the classical thirds (hairline to brow, brow to nose base,
// nose base to chin equal), 1 unit ≈ 92 mm of a real face.
#pragma once

#include <glm/vec2.hpp>

namespace facsimile::face::shape {

// Landmark positions shared by the mesh layout and the surface (x of the left side).
inline constexpr double kEyeX = 0.34, kEyeY = 0.15;        // eye centres
inline constexpr double kMouthY = -0.55;                   // the mouth line
inline constexpr double kNoseTipY = -0.20, kNoseBaseY = -0.32;
inline constexpr double kTempleX = 0.76, kTempleY = 0.15;  // where the jaw contour starts
inline constexpr double kTopY = 1.0, kChinY = -1.0;

// Skin surface depth at (x, y).
double skinZ(double x, double y);

// Point of the jaw contour for theta in [0, pi]: 0 = subject's right temple (x < 0),
// pi/2 = chin, pi = left temple.
glm::dvec2 jawPoint(double theta);
// Point of the forehead arc for phi in [0, pi]: 0 = left temple, pi/2 = hairline top,
// pi = right temple.
glm::dvec2 foreheadPoint(double phi);

}  // namespace facsimile::face::shape
