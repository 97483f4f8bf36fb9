// Region tracking over a sequence (paper §4.4, DESIGN §2): each frame, the face's
// planar model is fitted to the flow first — over the face less the feature
// regions, so that an expression is not read as head motion — then each eye, brow
// and the mouth to the flow minus the face's, each fit started from that region's parameters of the
// frame before (eq. 27). Then every region moves into the next frame: the face's
// corners by the face model, the others' points by the face model plus their own.
#pragma once

#include <array>

#include "core/image.h"
#include "motion/face_regions.h"
#include "motion/fit.h"

namespace facsimile::motion {

class RegionTracker {
 public:
  RegionTracker(const FaceRegions& initial, int width, int height, const FitOptions& fit = {});

  // Fits every region to `flow` (frame t → t+1; 2 channels; `covariance` as for
  // fitRegion) and moves the regions into frame t+1. A region whose fit fails
  // (too few usable pixels) is given no motion of its own that frame: it moves with
  // the face (and the face, failing, stays where it is).
  void step(const ImageF& flow, const ImageF* covariance);

  // The regions in the current frame (after `frames()` steps).
  [[nodiscard]] const FaceRegions& regions() const { return current_; }
  // The last step's fit of a region (parameters in that region's coordinates).
  [[nodiscard]] const FitResult& fit(RegionId id) const { return fits_[static_cast<int>(id)]; }
  // The centre of the region's pixels in the frame the last fit was made on.
  [[nodiscard]] Point fitCentre(RegionId id) const { return centres_[static_cast<int>(id)]; }
  [[nodiscard]] int frames() const { return frames_; }

 private:
  int width_, height_;
  FitOptions options_;
  FaceRegions current_;
  std::array<FitResult, kRegionCount> fits_{};
  std::array<Point, kRegionCount> centres_{};
  int frames_ = 0;
};

}  // namespace facsimile::motion
