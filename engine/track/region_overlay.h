// The tracked regions drawn over the input (overlay.mp4, side_by_side.mp4's middle
// panel, the viewer's overlay), one colour per kind of region.
#pragma once

#include <opencv2/core.hpp>

#include "motion/face_landmarks.h"
#include "motion/face_regions.h"

namespace facsimile::track {

// overlay.mp4 is at most this tall: an HD picture. A larger input is shown reduced,
// its regions drawn where they lie on it at that size (regions.json keeps the input's
// pixels), so that composing and encoding the overlay of a 1080p or 4K frame costs
// what a 720p one does (issue 18: a 1080p overlay took 6 ms of CPU a frame to
// encode, more than the rest of the video outputs together).
inline constexpr int kMaxOverlayHeight = 720;

// The colour (BGR) a region is drawn in.
cv::Scalar regionColour(motion::RegionId id);

// `frame` reduced to at most `maxHeight` rows, its aspect kept and its width even
// (what video encoders want); `frame` itself when it is no taller.
cv::Size reducedSize(cv::Size frame, int maxHeight);

// `regions` (pixels of a `from`-sized picture) where they lie on the same picture
// resized to `to` (pixel centres onto pixel centres, cv::resize's convention); the
// same for landmarks.
motion::FaceRegions regionsAt(const motion::FaceRegions& regions, cv::Size from, cv::Size to);
motion::Landmarks landmarksAt(const motion::Landmarks& points, cv::Size from, cv::Size to);

// The colour (BGR) the landmarks are dotted in.
inline const cv::Scalar kLandmarkColour{255, 255, 255};

// `colour` (8-bit BGR) with `regions` (none: null) outlined, the face's landmarks
// (none: null) dotted, and the frame's number in its corner, into `out` (reused when
// its size fits: a view into a larger picture is drawn in place).
void drawRegionOverlay(const cv::Mat& colour, const motion::FaceRegions* regions, int frame, cv::Mat& out,
                       const motion::Landmarks* landmarks = nullptr);

// `regions` and `landmarks` (pixels of a `from`-sized frame; none: null) and the
// frame's number drawn onto `out`, a picture of that frame at out's size, where they
// lie at that size.
void drawOverlayShapes(const motion::FaceRegions* regions, const motion::Landmarks* landmarks, cv::Size from,
                       int frame, cv::Mat& out);

// The same at `out`'s size (smaller than `colour`'s, or equal): `colour` reduced
// into `out` (io/image_reduce.h; `scratch` holds its intermediate step between
// calls) and the regions and landmarks drawn at the reduced size.
void drawReducedOverlay(const cv::Mat& colour, const motion::FaceRegions* regions, int frame, cv::Mat& out,
                        cv::Mat& scratch, const motion::Landmarks* landmarks = nullptr);

}  // namespace facsimile::track
