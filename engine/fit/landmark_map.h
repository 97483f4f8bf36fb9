// The iBUG 300-W 68-point markup mapped onto the generic face's 39 fitting points
// (face/feature_points.h, paper §3.1).
//
// Left and right: iBUG numbers the subject's RIGHT side first, which is the image's
// left — jaw 0 is by the subject's right ear, brow 17-21 and eye 36-41 are the
// subject's right brow and eye, 31 and 48 the right nostril wing and mouth corner.
// Our names are the subject's too ("eye_left" = the subject's left eye, on the
// image's right), so iBUG 36-41 become eye_right_*, 42-47 eye_left_*.
//
//   contour_00..11   the jaw line 0..16 resampled by arc length (0 and 16 are its ends)
//   brow_*_inner     21 / 22     brow_*_middle  19 / 24     brow_*_outer  17 / 26
//   eye_right_*      outer 36, inner 39, top = mean(37, 38), bottom = mean(40, 41)
//   eye_left_*       inner 42, outer 45, top = mean(43, 44), bottom = mean(46, 47)
//   nose             bridge 27, tip 30, right wing 31, left wing 35, base 33
//   mouth            corners 48 / 54, peaks 50 / 52, upper outer 51, lower outer 57,
//                    upper inner 62, lower inner 66
#pragma once

#include <array>

#include <glm/vec2.hpp>

#include "face/feature_points.h"
#include "fit/pts_file.h"

namespace facsimile::fit {

inline constexpr int kContourPointCount = 12;
using FittingPoints = std::array<glm::vec2, face::kFittingPointCount>;  // in kFittingPoints' order

// Where along the contour (0 = its start, 1 = its end, by arc length) each of the 12
// contour points sits. Equal steps unless the generic face spaces its own otherwise.
using ContourFractions = std::array<float, kContourPointCount>;
ContourFractions evenContourFractions();

// The 39 fitting points, in image pixels, from a 68-point markup.
FittingPoints fittingPointsFromIbug(const IbugPoints& ibug, const ContourFractions& contour = evenContourFractions());

// The index of a fitting point's name in kFittingPoints; Error if there is none.
int fittingIndex(std::string_view name);

}  // namespace facsimile::fit
