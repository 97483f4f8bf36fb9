// A picture reduced to a smaller size for what needs no more than that (a preview
// panel, the cascades' search): by the whole factor with the area filter (OpenCV's
// fast path: each pixel the mean of k×k), the rest bilinear. A non-whole area
// reduction of a 1080p frame costs several times as much for a picture no one can
// tell apart.
#pragma once

#include <opencv2/core.hpp>

namespace facsimile::io {

// `src` reduced (or, for a size not smaller, resized bilinearly) to `size` into
// `dst`; `scratch` holds the whole-factor step between calls.
void reduceImage(const cv::Mat& src, cv::Mat& dst, cv::Size size, cv::Mat& scratch);

}  // namespace facsimile::io
