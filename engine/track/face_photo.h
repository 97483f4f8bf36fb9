// The photo a tracked face's 3D face is fitted to (FaceAnimator::fitToFrame), which
// becomes its texture: the face's part of the frame with room round it — the fitting
// points' box and kPhotoMargin of its size again on every side (the mesh reaches past
// the points, to the hairline and the ears; a vertex past the photo's edge takes the
// edge) — reduced to at most kMaxPhotoSide on its longer side. A 1080p or 4K frame's
// face then costs the fit, the texture's upload and its memory what a small frame's
// does (issue 18: the whole 1080p frame as the texture took 70 ms to fit, 11 at 440×330).
#pragma once

#include <opencv2/core.hpp>

#include "fit/landmark_map.h"

namespace facsimile::track {

inline constexpr double kPhotoMargin = 0.5;
inline constexpr int kMaxPhotoSide = 1024;

// The photo cut from `colour` (8-bit, any channels), and `points` (the frame's
// pixels) moved onto it. Points off the frame altogether leave both as they are,
// for fit::fitToPhoto to refuse.
cv::Mat facePhoto(const cv::Mat& colour, fit::FittingPoints& points);

}  // namespace facsimile::track
