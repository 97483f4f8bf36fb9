// Patches of skin the six regions do not cover (issue 20): the cheeks (AU06), the
// nose's wings (AU09, AU10), the chin (AU17, and the jaw's drop: AU26, AU27), each
// eye's lower lid (AU07) and the philtrum (AU28). Each is looked at in a window
// placed by the face's proportions round the first frame's regions and carried by the face's corners
// (feature_window.h), as the eyes' are; its neutral picture is the mean of its windows over the neutral
// frames, and in each later frame it is found where that picture matches best —
// within kReachShare of the face's height, to about a tenth of a pixel (a parabola through
// the normalised cross-correlations round the best whole shift). What a patch
// reports is its displacement from where the face's corners carry it: the skin's own
// motion, against a picture that does not drift (no window follows its match).
//
// Where: with E the eyes' centres (D their distance) and V the height from their
// line to the mouth's middle, in the first frame —
//   cheek   under its eye, 0.1 D outward and 0.45 V down, 0.30 D × 0.22 D;
//   wing    0.1 D either side of the midline, 0.62 V down (the nostril and its
//           ala), 0.2 D square;
//   chin    on the midline, 0.65 of the way from the mouth's lowest point to the
//           face's bottom edge, 0.3 D × 0.2 D, looked for within kChinReachShare;
//   lid     the lower lid's margin: the middle half of its eye quad's width, 0.65-0.95
//           of its height down;
//   eye     the eye quad itself: the eyes found this frame, to measure the others
//           against (the eye windows of eye_appearance.h follow their eyes a third
//           of the way a frame, and lag a face quad the jaw drags);
//   philtrum on the midline, 0.1 D above the mouth's top (the skin a lip suck, AU28,
//           draws down after the upper lip, and an upper lip raiser lifts), 0.25 D ×
//           0.12 D.
#pragma once

#include <array>
#include <vector>

#include "core/image.h"
#include "motion/affine_map.h"
#include "motion/face_regions.h"
#include "motion/feature_window.h"

namespace facsimile::motion {

enum class SkinPatch {
  CheekLeft, CheekRight, WingLeft, WingRight, Chin, LidLeft, LidRight,
  EyeLeft, EyeRight,  // the eyes themselves: where they are this frame, what the others are measured against
  Philtrum  // the skin just above the lips
};
constexpr int kSkinPatchCount = 10;

// How far a patch is looked for, as a share of the face's height: a cheek rises by
// 2% of it at the most (the 3D face's AU06), a chin by 2%.
inline constexpr double kReachShare = 0.035;
// The chin's: a jaw dropping wide open (AU27) takes it 0.13 of the face's height down.
inline constexpr double kChinReachShare = 0.15;

class SkinPatches {
 public:
  explicit SkinPatches(const FaceRegions& initial);

  // A neutral frame: each patch's window joins its template (`face`: the face's quad now).
  void learn(const ImageF& image, const std::vector<Point>& face);
  void finishLearning();
  [[nodiscard]] bool learnt() const { return learnt_; }

  struct Look {
    Point shift{};          // from where the face carries the patch, start-frame pixels
    double similarity = 1;  // NCC of the best match
  };
  // Every patch in `image` where the face's quad is `face` (after finishLearning()).
  [[nodiscard]] std::array<Look, kSkinPatchCount> look(const ImageF& image, const std::vector<Point>& face) const;

  // A patch's centre in the start frame (for the overlay and tests).
  [[nodiscard]] Point centreAtStart(SkinPatch p) const { return windows_[static_cast<int>(p)].centre(); }
  // Where patch `p` is found in `look`, in the image `toNow` carries the start frame
  // into (the affine map of the face's first quad onto this frame's).
  [[nodiscard]] Point found(SkinPatch p, const Look& look, const AffineMap& toNow) const;

 private:
  std::vector<Point> faceAtStart_;
  std::vector<FeatureWindow> windows_;
  bool learnt_ = false;
};

}  // namespace facsimile::motion
