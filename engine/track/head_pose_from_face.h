// The head's pose read off the tracked face quadrilateral (paper §4.4: the face's
// planar model, whose corners the tracker moves), for the 3D face of `track` — its
// head movements AU51-56 (face/action_units.h) — and animation.glb's head rotation.
//
// The tracked face is a patch of skin on a head seen through a pinhole camera; its
// first frame in a track is taken as frontal (pose 0) and each later quad is read
// against it (Black & Yacoob 1997: the planar model's quadratic terms p0, p1 are the
// yaw and pitch, its curl the roll — here read accumulated, from the corners, rather
// than summed frame to frame, so they do not drift):
//   roll   the turn of the quad's left-to-right direction (top and bottom edges
//          together) in the image;
//   yaw    the perspective of a vertical edge turning away: the side of the face that
//          turns from the camera gets farther and shorter. A flat face of width W at
//          distance Z turned by θ puts its edges at Z ± (W/2)sin θ, so the ratio of
//          the right edge's height to the left's (against the first frame's ratio) is
//          r = (k - s/2)/(k + s/2) with s = sin θ and k = Z/W = f/w (f the focal length,
//          w the face's width in pixels when frontal): s = 2k(1 - r)/(1 + r);
//   pitch  the same with the bottom edge's width against the top's.
// A uniform scale (moving closer) and a shift (moving sideways) leave those ratios
// alone, so they are not read as turns. The focal length is not known for a video:
// assumedFocalPixels takes the frame's width (a 53° horizontal field of view, a
// webcam's usual); with a longer lens the turns read smaller than they are, with a
// shorter one larger. A roll is read exactly; yaw and pitch are first-order in the
// face's flatness (the nose and the contour do not lie in one plane).
#pragma once

#include <glm/gtc/quaternion.hpp>
#include <vector>

#include "face/action_units.h"
#include "motion/region_pixels.h"

namespace facsimile::track {

// The focal length assumed for a frame `width` pixels wide.
double assumedFocalPixels(int width);

// The pose of `current` (four corners: top-left, top-right, bottom-right,
// bottom-left, image pixels) against `first`, the same face's quad when frontal.
// Zero for a degenerate quad (an edge under a pixel).
face::HeadPose headPoseFromFaceQuad(const std::vector<motion::Point>& first, const std::vector<motion::Point>& current,
                                    double focalPixels);

// The pose as AU51-56 intensities on 0..1 (face::kHeadAngleDegrees at 1, clamped
// there): one of each pair is set, the other 0.
void setHeadAus(const face::HeadPose& pose, face::AuIntensities& intensities);
// The rotation face::applyHeadPose makes, as a unit quaternion (about the neck pivot
// face::kNeckPivot), taken from applyHeadPose itself so the two cannot disagree.
glm::quat headRotation(const face::HeadPose& pose);

}  // namespace facsimile::track
