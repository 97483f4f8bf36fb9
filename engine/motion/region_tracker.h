// Region tracking over a sequence (paper §4.4, DESIGN §2). Each frame, the face's
// planar model is fitted to the flow first — over the face less the feature
// regions, so that an expression is not read as head motion — then each eye, brow
// and the mouth to the flow minus the face's, each fit started from that region's
// parameters of the frame before (eq. 27). Points move by the face model plus, for
// a feature, its own: the face's and eyes' corners, the brows' and mouth's outlines.
//
// Drift. Summing frame-to-frame motions integrates their errors: on the synthetic
// 60-frame sequence with the project's own flow the corners wandered 7-22 px. So
// the tracker can be anchored: given also the flow from the first (neutral) frame
// to the next one, it fits the same hierarchy to that on the first frame's regions
// and places the regions from it — the accumulated motion since the neutral frame,
// which is also what drives the AU intensities (DESIGN §3). The frame-to-frame fits
// remain the per-frame velocities of eq. 7-11 and Table 2.
#pragma once

#include <array>
#include <limits>
#include <memory>

#include "core/image.h"
#include "core/worker.h"
#include "motion/face_regions.h"
#include "motion/fit.h"

namespace facsimile::motion {

// One fit of the whole hierarchy: each region's model, in coordinates centred on
// the region's pixels in the frame it was fitted on.
struct RegionFits {
  std::array<FitResult, kRegionCount> fits{};
  std::array<Point, kRegionCount> centres{};

  [[nodiscard]] const FitResult& operator[](RegionId id) const { return fits[static_cast<int>(id)]; }
  // Where `regions` (the geometry the fit was made on) move under these motions.
  [[nodiscard]] FaceRegions moved(const FaceRegions& regions) const;
};

// How the face and the features are fitted. The defaults were chosen on the
// synthetic 60-frame sequence with the project's flow (tests/gpu/region_tracking_test):
// the robust fit places the face best (its skin pixels near a moving feature follow
// the feature, and robust weights drop them), least squares the features.
struct TrackerOptions {
  FitOptions face{FitMethod::Robust};
  FitOptions features{FitMethod::LeastSquares};
};

// Fits the hierarchy to `flow` over `regions` (width×height frames), starting each
// region from `start` (eq. 27). A region with too few usable pixels gets no motion
// of its own (and a failed face none at all); its FitResult says ok = false.
RegionFits fitHierarchy(const ImageF& flow, const ImageF* covariance, const FaceRegions& regions, int width,
                        int height, const RegionFits& start, const TrackerOptions& options);

class RegionTracker {
 public:
  RegionTracker(const FaceRegions& initial, int width, int height, const TrackerOptions& options = {});

  // Frame t → t+1 from the flow between them alone: fits and moves every region.
  void step(const ImageF& flow, const ImageF* covariance);
  // The same, anchored: `fromFirst` is the flow from the anchor frame (the first,
  // until reanchor()) to frame t+1, which places the regions (see above); `flow`
  // still gives the velocities.
  void step(const ImageF& flow, const ImageF* covariance, const ImageF& fromFirst, const ImageF* fromFirstCovariance);
  // The anchored step and checkAnchor(anchorFrame, current, fromFirst) in one, the
  // check beside the fits.
  void step(const ImageF& flow, const ImageF* covariance, const ImageF& fromFirst, const ImageF* fromFirstCovariance,
            const ImageF& anchorFrame, const ImageF& current);

  [[nodiscard]] const FaceRegions& regions() const { return current_; }  // in frame frames()
  // The regions in the anchor frame: the first one, or the last re-anchoring's.
  [[nodiscard]] const FaceRegions& anchor() const { return anchor_; }
  // The anchored step's photometric check (motion/anchor_match.h): how well the flow
  // from the anchor frame carries the anchor's face onto `current`. Call after an
  // anchored step(); anchorStale() reads it. Without it, only the flow's own
  // criteria below apply.
  void checkAnchor(const ImageF& anchorFrame, const ImageF& current, const ImageF& fromFirst);
  [[nodiscard]] double anchorMismatch() const { return mismatch_; }  // NaN: not checked
  // Whether the anchor has stopped serving: the face has moved more than
  // kReanchorDistance px since it, its model found no usable flow, or the flow from
  // it no longer carries the anchor's face onto this frame (median grey-level
  // mismatch above kStaleMismatch: a head turning away, motion the flow's pyramid
  // cannot follow). Not the face model's residual: the skin around a feature moves
  // with the expression, which the planar model cannot explain, and the residual of
  // a surprise's peak (2.9 px on the demo) is larger than that of a failing flow.
  // Then the caller re-anchors on the current frame (and gives flow from that frame
  // from then on); drift restarts from there. Never while an eye is less than
  // kOpenEye of its first height open: a closed eye as the anchor would stay closed
  // (its strip of pixels hardly sees the lids reopen). Also when a feature has
  // drifted: it lies, somewhere along its outline, more than kFeatureDrift face
  // heights from where the head's motion alone (the face corners' affine map) would
  // have taken its first outline. reanchor() then puts such a feature back there —
  // an expression's deformation is smaller than that.
  [[nodiscard]] bool anchorStale() const;
  void reanchor();
  static constexpr double kFeatureDrift = 0.12;
  static constexpr double kReanchorDistance = 12.0;
  // Grey levels (0-255). The demo's synthetic faces peak at 0.7 (shading follows
  // the deformed normals); Megamind.avi's faces sit at 1.5-3 with the flow right
  // and reach 7-18 where it fails.
  static constexpr double kStaleMismatch = 4.0;
  static constexpr double kOpenEye = 0.6;
  // The last step's frame-to-frame fits (velocities).
  [[nodiscard]] const RegionFits& velocities() const { return velocities_; }
  [[nodiscard]] const FitResult& fit(RegionId id) const { return velocities_[id]; }
  // Anchored steps only: the motion from the anchor frame to the current one, on the
  // anchor frame's regions.
  [[nodiscard]] const RegionFits& accumulated() const { return accumulated_; }
  [[nodiscard]] int frames() const { return frames_; }

 private:
  void checkSize(const ImageF& flow) const;
  void checkFrames(const ImageF& anchorFrame, const ImageF& current) const;  // the anchor check's frames
  // The anchored step, with the anchor check when the frames are given.
  void anchoredStep(const ImageF& flow, const ImageF* covariance, const ImageF& fromFirst,
                    const ImageF* fromFirstCovariance, const ImageF* anchorFrame, const ImageF* current);
  // Whether a feature has drifted (see anchorStale), and where the head alone puts it.
  [[nodiscard]] bool drifted(RegionId id, std::vector<Point>* expected = nullptr) const;

  int width_, height_;
  TrackerOptions options_;
  FaceRegions initial_, anchor_, current_;
  RegionFits velocities_, accumulated_;
  int frames_ = 0;
  bool freshAnchor_ = true;  // no anchored step since the (re-)anchoring
  double mismatch_ = std::numeric_limits<double>::quiet_NaN();  // of the last anchored step's checkAnchor()
  // The anchored step's two fits are independent: the one from the anchor runs here
  // beside the velocities' (the flow's device is idle by then, its cores free).
  // Shared, so that the tracker stays copyable; a copy's steps queue behind.
  std::shared_ptr<Worker> worker_ = std::make_shared<Worker>();
};

}  // namespace facsimile::motion
