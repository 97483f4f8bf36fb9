// The face's own frame (issue 18): each tracked frame's face is resampled into a
// working image in which it has a canonical size, so that the flow, the region fits,
// the photometric checks and the AU measures cost and read the same whatever the
// camera's resolution — a 90-px face is enlarged, a 700-px one reduced (with
// OpenCV's area filter, which averages every input pixel it covers: no aliasing).
//
// The map is an axis-aligned scale and a shift, from input pixels to face-frame
// pixels, with OpenCV's pixel-centre convention (cv::resize):
//   face = (input - origin + 0.5) · scale - 0.5
// `origin` is a whole pixel and the scale is the working size over the crop's, so
// the crop resizes exactly onto the working image; the two axes' scales differ only
// by the crop's rounding to whole pixels (< 0.5%).
//
// A frame is placed round a face (FaceFrame::around: the face quad's height at
// kCanonicalFaceHeight, its box in the middle) and kept while the face stays within
// its margin and near its canonical size (holds()), so the anchor flow and the step
// flow compare like with like; the tracker (track/frame_tracker.h) places a new one
// otherwise, and that is a re-anchoring.
#pragma once

#include <opencv2/core.hpp>

#include "core/image.h"
#include "flow/roi.h"
#include "motion/face_regions.h"
#include "motion/region_tracker.h"

namespace facsimile::track {

// The face quad's height in the face frame (motion::quadHeight: the mean of its left
// and right edges). Chosen by measurement: the synthetic closed loop at several
// sizes (docs/face_frame.md).
inline constexpr double kCanonicalFaceHeight = 160.0;
// Around the face's box in the working image, on every side: room for the flow's
// own margin and the motion until a re-anchoring (flow::kRoiMargin +
// RegionTracker::kReanchorDistance), and for the head to move a fifth of the face's
// height before the frame is placed again.
inline constexpr double kFramePad = 24.0 + 12.0 + 0.2 * kCanonicalFaceHeight;
// The face may grow or shrink by this factor before the frame is placed again.
inline constexpr double kScaleTolerance = 1.2;

// The working image's size: the face's box (at most as wide as tall) and the pad.
cv::Size faceFrameSize();

// The box round every point of `regions`.
flow::Box regionsBox(const motion::FaceRegions& regions);

class FaceFrame {
 public:
  FaceFrame() = default;
  // The frame round `regions` (input pixels) of a width×height input.
  static FaceFrame around(const motion::FaceRegions& regions, int width, int height);

  [[nodiscard]] motion::Point toFace(const motion::Point& p) const;
  [[nodiscard]] motion::Point toInput(const motion::Point& p) const;
  [[nodiscard]] motion::FaceRegions toFace(const motion::FaceRegions& regions) const;
  [[nodiscard]] motion::FaceRegions toInput(const motion::FaceRegions& regions) const;
  // Frame-to-frame fits in the face frame as the same motion in input pixels (the
  // models of paper eq. 1-6 in region-centred coordinates: translations over the
  // scale, the linear terms by the ratio of the axes' scales, the quadratic ones
  // times the scale; the RMS residual over the mean scale).
  [[nodiscard]] motion::RegionFits toInput(const motion::RegionFits& fits) const;
  // The flow's field in the face frame (face pixels a frame) as one over the input's
  // width×height, NaN outside the frame.
  void flowToInput(const ImageF& flow, ImageF& out) const;

  // `gray` (the input, one channel) resampled into the working image `out`: area
  // filtered where the face is reduced (by whole factors, the rest bilinear),
  // bilinear where enlarged, the input's edge repeated where the frame reaches past
  // it. Its cost is bounded by the face's pixels, not the frame's. `scratch` holds
  // the whole-factor reduction, kept by the caller between frames.
  void resample(const ImageF& gray, ImageF& out, cv::Mat& scratch) const;

  // Whether `regions` (face frame pixels) still fit this frame: their box at least
  // the flow's margin and the motion until a re-anchoring inside the working image,
  // and the face quad within kScaleTolerance of its canonical height.
  [[nodiscard]] bool holds(const motion::FaceRegions& regions) const;

  [[nodiscard]] double scaleX() const { return scaleX_; }
  [[nodiscard]] double scaleY() const { return scaleY_; }
  [[nodiscard]] cv::Rect crop() const { return crop_; }  // the input's pixels the working image covers

 private:
  cv::Rect crop_;  // in input pixels (may reach past the input)
  cv::Size size_;  // the working image
  double scaleX_ = 1.0, scaleY_ = 1.0;
  int inputWidth_ = 0, inputHeight_ = 0;
};

}  // namespace facsimile::track
