// One row of side_by_side.mp4, as the paper shows its results (Fig. 12-14): the
// input frame | the tracked regions drawn on it | the 3D face driven by what was read.
#pragma once

#include <opencv2/core.hpp>

namespace facsimile::track {

// `input` and `overlay` are the frame's size, `face` any size (scaled to the frame's
// height, aspect kept); all 8-bit BGR. `out` is reused when its size fits.
void composeSideBySide(const cv::Mat& input, const cv::Mat& overlay, const cv::Mat& face, cv::Mat& out);

// The width of that row for a frame `size` and a `face` picture.
cv::Size sideBySideSize(cv::Size frame, cv::Size face);

}  // namespace facsimile::track
