// The tracked regions drawn over the input (overlay.mp4, side_by_side.mp4's middle
// panel, the viewer's overlay), one colour per kind of region.
#pragma once

#include <opencv2/core.hpp>

#include "motion/face_regions.h"

namespace facsimile::track {

// The colour (BGR) a region is drawn in.
cv::Scalar regionColour(motion::RegionId id);

// `colour` (8-bit BGR) with `regions` (none: null) outlined and the frame's number
// in its corner, into `out` (reused when its size fits: a view into a larger picture
// is drawn in place).
void drawRegionOverlay(const cv::Mat& colour, const motion::FaceRegions* regions, int frame, cv::Mat& out);

}  // namespace facsimile::track
