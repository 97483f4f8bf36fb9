// The brows found on the image (issue 19: features placed on what the image shows).
//
// Placed by proportion inside the face cascade's box, the brow outlines of a
// 400×300 webcam video sat 0.07 inter-ocular distances (IOD) under the brows an
// independent landmark detector finds, on the lids' creases, and an animated
// film's large-browed faces put them 0.3 IOD low. A brow is the darkest horizontal
// band over its eye, darker than the skin of the forehead above it and of the lid
// below it: a valley of the rows' mean grey over the brow's middle columns, between
// the forehead and the eye. Its row is where the outline goes.
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "motion/region_pixels.h"

namespace facsimile::motion {

// The row of the brow over the eye quad `eye` in `grey` (8-bit, one channel), for
// a face `faceHeight` pixels tall whose brow outline by proportion is `brow`: the
// strongest valley of the rows' mean over the brow's middle columns, from a fifth of
// the face's height over the eye's top edge down to it. None where no row is darker
// than its neighbours a brow's thickness above and below by 3 grey levels.
std::optional<double> findBrowRow(const cv::Mat& grey, const std::vector<Point>& brow, const std::vector<Point>& eye,
                                  double faceHeight);

// `brow` moved up or down so that its middle lies on `row`.
std::vector<Point> browOnRow(const std::vector<Point>& brow, double row);

}  // namespace facsimile::motion
