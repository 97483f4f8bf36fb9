// One row of side_by_side.mp4, as the paper shows its results (Fig. 12-14): the
// input frame | the tracked regions drawn on it | the 3D face driven by what was read.
// Its panels are at most kMaxPanelHeight tall: an HD input is shown reduced (its
// regions drawn at the reduced size, where they lie on the input), so that composing
// and encoding the row costs what a small frame's does.
#pragma once

#include <opencv2/core.hpp>

#include "motion/face_landmarks.h"
#include "motion/face_regions.h"

namespace facsimile::track {

inline constexpr int kMaxPanelHeight = 480;

// The width and height of that row for a frame `size` and a `face` picture.
cv::Size sideBySideSize(cv::Size frame, cv::Size face);
// The row of `input` (frame number `frame`, its `regions` and `landmarks` drawn in the
// middle panel by track/region_overlay.h; none: null) and `face`, any size (scaled to
// the row's height, aspect kept); both 8-bit BGR. `out` is reused when its size fits,
// and `scratch` holds a reduction's intermediate step between calls.
void composeSideBySide(const cv::Mat& input, const motion::FaceRegions* regions, int frame, const cv::Mat& face,
                       cv::Mat& out, cv::Mat& scratch, const motion::Landmarks* landmarks = nullptr);

}  // namespace facsimile::track
