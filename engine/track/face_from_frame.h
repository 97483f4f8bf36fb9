// The generic face fitted to a tracked frame of a video and textured with it, as
// `track` and `view` show the person's own face unless one is given: its 39 fitting
// points from the frame's 68 landmarks where it has them (the person's own eyes,
// brows, nose, mouth and jaw), else placed from the tracked regions by the generic
// face's proportions (the regions are padded boxes round the features).
#pragma once

#include <opencv2/core.hpp>

#include "fit/face_source.h"
#include "motion/face_landmarks.h"
#include "motion/face_regions.h"

namespace facsimile::track {

// `frame` (1-based) names the frame in the description and in errors; InputError
// where the fit refuses the points (fit/photo_fit.h).
fit::FaceAssets faceFromFrame(const cv::Mat& colour, const motion::FaceRegions& regions, int frame,
                              const motion::Landmarks* landmarks);

}  // namespace facsimile::track
