// The generic face's named points. The paper fits its face with 39 of them (§3.1):
// 12 on the contour, 6 on the brows, 8 on the eyes, 5 on the nose and 8 on the mouth.
// Left and right are the subject's (left = +x, the viewer's right).
//
// The order is fixed: FaceMesh::features lists these 39 first, in this order, and
// the fit to a photo (engine/fit/) maps the iBUG 300-W 68 points onto them.
#pragma once

#include <array>
#include <string_view>

namespace facsimile::face {

inline constexpr int kFittingPointCount = 39;

inline constexpr std::array<std::string_view, kFittingPointCount> kFittingPoints = {
    // Contour: along the jaw from the subject's right temple (viewer's left, level
    // with the eyes) down round the chin to the left temple.
    "contour_00", "contour_01", "contour_02", "contour_03", "contour_04", "contour_05",  //
    "contour_06", "contour_07", "contour_08", "contour_09", "contour_10", "contour_11",  //
    // Brows: inner end, highest point, outer end.
    "brow_right_inner", "brow_right_middle", "brow_right_outer",  //
    "brow_left_inner", "brow_left_middle", "brow_left_outer",     //
    // Eyes: corners, and the lid margins' midpoints (top = upper lid, bottom = lower).
    "eye_right_inner", "eye_right_outer", "eye_right_top", "eye_right_bottom",  //
    "eye_left_inner", "eye_left_outer", "eye_left_top", "eye_left_bottom",      //
    // Nose: bridge between the eyes, tip, the wings' outer edges, the base (subnasale).
    "nose_bridge", "nose_tip", "nose_right_wing", "nose_left_wing", "nose_base",  //
    // Mouth: corners, the upper lip's two peaks (Cupid's bow) and outer midpoint,
    // the lower lip's outer midpoint, and the inner (opening) midpoints of both lips.
    "mouth_right_corner", "mouth_left_corner", "upper_lip_right_peak", "upper_lip_left_peak",  //
    "upper_lip_outer", "lower_lip_outer", "upper_lip_inner", "lower_lip_inner",                //
};

}  // namespace facsimile::face
