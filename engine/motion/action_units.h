// From region motion to facial actions (paper §4.5, Tables 2 and 3; DESIGN §3).
//
// Table 2: each frame's motion quantities (eq. 7-11, the frame-to-frame fits) are
// compared with thresholds θ learnt from the first `neutralFrames` frames, where the
// face is taken to be at rest: θ = max(3 × RMS over those frames, a floor of what
// is visible at all), per region and quantity.
//
// Table 3, extended as FACS describes the movements: AU intensities come from each
// feature's deformation since the first frame — its tracked outline against its
// first one, after the head's motion is taken out (the affine map that takes the
// face's corners back onto their first positions) — less the person's neutral,
// measured in units of the face's height so that the scale does not depend on how
// big the face is in the picture, mapped linearly onto OpenFace's 0-5 (5 at the
// saturation values below). Each measure first loses a dead zone of 3× its spread
// over the neutral frames: a small face in a noisy webcam picture shakes its eyes'
// shapes by more than a small expression would. Presence (AUxx_c) is intensity ≥ 1.
// Read from the shapes, the AUs do not depend on how the tracker got there
// (re-anchoring included).
//
// Three things keep a real face at rest reading 0 (issue 19):
//  - the eyes' closure is read from their picture (eye_appearance.h) where the
//    frame is given, not from the eye quads, whose flow cannot follow a lid;
//  - the brows are measured against the eyes under them, where their pictures are,
//    not against the face quad alone, which slides on a real face;
//  - the neutral is the person's: the median of each measure over the last half
//    minute, the neutral frames counting as 2.5 seconds of it (OpenFace normalises
//    each person by the median of their descriptors), so a slow change of the face's
//    rest — or of the tracker's hold on it — is not read as an expression.
// And where the face's 68 landmarks are given (face_landmarks.h; `track --init
// auto`), the brows' heights and the mouth's width are theirs, found afresh each
// frame rather than carried by the flow, and a closure one eye's picture reads alone
// counts only where the landmarks' eye has narrowed too.
//
//   brows:  inner / outer end raised → AU1 / AU2; lowered → AU4
//   eyes:   opened wider → AU5 (only as far as both their pictures have changed from
//           their usual ones, never while the pictures see them closing); closed →
//           AU43 (eyes closed) throughout, AU45 for the first `blinkSeconds` of a
//           closure (a blink); each eye's closure either way → AU45_L, AU45_R; the
//           lower lids raised, the eyes' pictures narrowed as far and the cheeks not
//           the cause → AU7 (and that narrowing is no closure)
//   mouth:  corners up → AU12 (given the frame, only as far as the ends of the lips'
//           line rise on the picture too: lip_appearance.h); corners down → AU15;
//           widened with the corners level → AU20; narrowed with the lips together →
//           AU18; narrowed a little with the corners tucked up and the ends of the lips'
//           line risen on the picture → AU14; the red thinned on the picture with the
//           mouth narrowed beyond a pressing's share → AU23; pressed (thinner) beyond
//           that → AU24; the lips' red thinned on the picture with
//           the philtrum drawn down after it (more than a pressing draws it), or far
//           more than a pressing thins it → AU28;
//           opened → AU25, then AU26, then AU27 as it opens wider. The corners
//           count as up or down only against both lips' middles alike (an opening
//           jaw drops them below the upper lip but not the lower). Given the frame,
//           the lips count as parted only as far as their picture shows them parted
//           (lip_finder.h's dark band), as pressed only where it shows them together
//           and thinner;
//           the width is against the eye windows' distance (the landmarks' corners
//           against their eyes' where they are given).
//   skin (given the frame; skin_patches.h, each against the eyes found this frame):
//           cheeks up, beyond what a smile's corners and a wrinkled nose lift them →
//           AU6; the nose's wings and the upper lip's middle up, told apart by their
//           proportions (non_negative_fit.h) → AU9, AU10; the chin up → AU17; the
//           chin down → AU26 only as far as it has dropped, AU27 beyond AU26's drop;
//           the philtrum down → AU28 (with the lips' red thinned, above).
//   one side alone: each brow's AU1, AU2, AU4 and each mouth corner's AU12, AU15 on the
//           same scales (AU01_L … AU15_R, the subject's left first; the AU's own value is
//           both sides' mean), a corner's lift less the share the other corner's pull
//           gives it.
#pragma once

#include <array>
#include <optional>
#include <deque>
#include <string>
#include <string_view>
#include <vector>

#include "core/image.h"
#include "motion/eye_appearance.h"
#include "motion/face_landmarks.h"
#include "motion/face_regions.h"
#include "motion/lip_appearance.h"
#include "motion/region_tracker.h"
#include "motion/skin_patches.h"

namespace facsimile::motion {

// The six quantities of eq. 7-11, in Table 2's order.
enum class Quantity { Horizontal, Vertical, Divergence, Deformation, Curl, Curvature };
constexpr int kQuantityCount = 6;
std::string_view quantityName(Quantity q);  // horizontal, vertical, divergence, ...
// Table 2's label for a value beyond +θ or below -θ ("" inside).
std::string_view actionLabel(Quantity q, double value, double threshold);

struct ActionUnitOptions {
  int neutralFrames = 10;     // frames at rest at the start of a sequence
  double fps = 25.0;          // for the blink duration
  double blinkSeconds = 0.5;  // a closure up to this long is a blink (AU45)
  // The person's neutral follows the median of the last `neutralSeconds` of each
  // measure, the neutral frames' mean counting as `priorSeconds` of them.
  double neutralSeconds = 30.0;
  double eyeNeutralSeconds = 8.0;  // the eyes' height's (AU05)
  double priorSeconds = 2.5;
};

// The AUs reported, in OpenFace's naming and order.
const std::vector<std::string>& actionUnitNames();  // "AU01", "AU02", ...
// Whether `au` (a bilateral name, "AU12") is read on each side as well: "AU12_L" and
// "AU12_R" are among actionUnitNames(). A face driven by both its sides and the AU
// would move twice (AU45's sides are each eye's closure, which the face has no
// one-sided targets for).
bool readOnEachSide(std::string_view au);

class ActionUnitEstimator {
 public:
  ActionUnitEstimator(const FaceRegions& initial, const ActionUnitOptions& options = {});

  // One tracked frame: its frame-to-frame fits and the regions in it.
  // `image`: the frame the regions lie in, for what is read from the picture (the
  // eyes' closure and widening, the lips parted or together); null: from the
  // regions alone. `landmarks`: the face's 68 points in that frame
  // (face_landmarks.h), which confirm a closure one eye's picture reads alone and
  // give the brows' heights and the mouth's width; given in every frame or never.
  void addFrame(const RegionFits& velocities, const FaceRegions& regions, const ImageF* image = nullptr,
                const Landmarks* landmarks = nullptr);
  // Each eye's look in the last frame (eye_appearance.h), left then right; as at rest
  // until the neutral frames are in, or without an image.
  [[nodiscard]] const std::array<EyeLook, 2>& eyeLooks() const { return looks_; }

  [[nodiscard]] bool calibrated() const { return frames_ >= options_.neutralFrames; }
  // Table 2 labels of the last frame for one region, per quantity ("" within ±θ or
  // while calibrating); the quantities themselves.
  [[nodiscard]] std::array<std::string_view, kQuantityCount> labels(RegionId id) const;
  [[nodiscard]] std::array<double, kQuantityCount> quantities(RegionId id) const;
  [[nodiscard]] double threshold(RegionId id, Quantity q) const;
  // Intensities 0-5 of the last frame, in actionUnitNames() order (0 while calibrating).
  [[nodiscard]] const std::vector<double>& intensities() const { return intensities_; }
  [[nodiscard]] double intensity(std::string_view au) const;

 private:
  // The accumulated measures the AUs are read from, before the neutral baseline.
  struct Measures {
    double innerRaise = 0, outerRaise = 0, browLower = 0;  // brows, fractions of face height
    // Each brow's alone and each mouth corner's lift, the subject's left (L) and right (R).
    double innerRaiseL = 0, innerRaiseR = 0, outerRaiseL = 0, outerRaiseR = 0, browLowerL = 0, browLowerR = 0;
    double cornerLiftL = 0, cornerLiftR = 0;
    double eyeOpen = 0;                                     // relative change of eye height
    double upperLidRise = 0;  // the upper lids' margins on the picture, the eyes' first quad heights, up positive
    double cornerLift = 0;                                  // mouth corners vs centre, face heights
    double mouthWidth = 0, mouthHeight = 0;                 // relative changes
    // The dark band between the lips on the picture (lip_finder.h), in the first
    // outline's heights, lengths scaled by the eyes' distance.
    double lipsGap = 0;
    double lipsThick = 0;  // the lips' darkness round their line on the picture, the same units
    double mouthDark = 0;  // the mouth's dark opening on the picture (lip_finder.h's darkOpening), the same units
    double aspectLeft = 0, aspectRight = 0;  // the landmarks' eye aspect ratios (0 without them)
    // The landmarks' own say on the skin patches' AUs, in eyes' distances, up
    // positive (0 without them): the lower lids against the eyes' corners (AU06),
    // the nose's wings against the eyes (AU09), the upper lip towards the nose
    // (AU10), the chin against the eyes (AU17).
    double lidsUpL = 0, wingsUpL = 0, lipToNoseL = 0, chinUpL = 0;
    double mouthOpenL = 0;  // the landmarks' inner lips' gap, eyes' distances
    double lipsRedL = 0;    // the landmarks' lips' red at their middle, both lips, eyes' distances
    // The skin patches' rise (skin_patches.h), face heights, up positive: both
    // cheeks', both nose wings', the chin's, both lower lids'.
    double cheekRise = 0, wingRise = 0, chinRise = 0, lidRise = 0;
    double philtrumRise = 0;  // the skin just above the lips, face heights, up positive
    // The mouth outline's upper and lower lip middles' rise against the face, face heights.
    double upperLipRise = 0, lowerLipRise = 0;
    // The lips' picture (lip_appearance.h): each lip's red thinned (its first heights),
    // each end of their line risen against its middle (face heights; the subject's left, right).
    double upperThin = 0, lowerThin = 0, lineEndL = 0, lineEndR = 0;
  };
  static constexpr double Measures::*kFields[] = {
      &Measures::innerRaise,  &Measures::outerRaise, &Measures::browLower, &Measures::eyeOpen,
      &Measures::cornerLift,  &Measures::mouthWidth, &Measures::mouthHeight, &Measures::lipsGap,
      &Measures::lipsThick,   &Measures::aspectLeft, &Measures::aspectRight, &Measures::lidsUpL,
      &Measures::wingsUpL,    &Measures::lipToNoseL, &Measures::chinUpL,     &Measures::cheekRise,
      &Measures::wingRise,    &Measures::chinRise,   &Measures::lidRise,     &Measures::upperLipRise,
      &Measures::lowerLipRise, &Measures::innerRaiseL, &Measures::innerRaiseR, &Measures::outerRaiseL,
      &Measures::outerRaiseR,  &Measures::browLowerL,  &Measures::browLowerR,  &Measures::cornerLiftL,
      &Measures::cornerLiftR, &Measures::upperLidRise, &Measures::mouthDark, &Measures::mouthOpenL,
      &Measures::upperThin,   &Measures::lowerThin,  &Measures::lineEndL,   &Measures::lineEndR,   &Measures::lipsRedL,
      &Measures::philtrumRise};
  // The one-sided measures, the subject's left then right.
  static constexpr double Measures::*kInnerRaise[] = {&Measures::innerRaiseL, &Measures::innerRaiseR};
  static constexpr double Measures::*kOuterRaise[] = {&Measures::outerRaiseL, &Measures::outerRaiseR};
  static constexpr double Measures::*kBrowLower[] = {&Measures::browLowerL, &Measures::browLowerR};
  static constexpr double Measures::*kCornerLift[] = {&Measures::cornerLiftL, &Measures::cornerLiftR};
  static constexpr double Measures::*kLineEnd[] = {&Measures::lineEndL, &Measures::lineEndR};
  // Where the eye windows are in a frame, and that frame's lengths over the start
  // frame's by their distance: found once a frame, for every measure against the eyes.
  struct EyesNow {
    std::array<Point, 2> centres;  // left, right
    double scale = 1.0;
  };
  [[nodiscard]] EyesNow eyesNow(const FaceRegions& regions) const;
  // How far the face quad's shape has lately changed (0-1): a jaw's drop or return
  // stretching it, which the eye windows lag.
  [[nodiscard]] double quadReshaped() const;
  Measures measure(const FaceRegions& regions, const EyesNow& eyes) const;
  // Everything measured in a frame (action_unit_measures.cpp): measure()'s shapes, the
  // skin patches and the lips' middles against the eyes, the lips on the picture, the
  // landmarks' own measures.
  Measures measureFrame(const FaceRegions& regions, const ImageF* image, const Landmarks* landmarks);
  // The frame's intensities into intensities_ (action_unit_intensities.cpp) from its
  // measures `now` and their change `d` from the person's neutral, less dead zones.
  void readIntensities(const Measures& now, const Measures& d, const ImageF* image, const Landmarks* landmarks);
  // A measure's neutral now: the running median over the last `seconds`
  // (ActionUnitOptions::neutralSeconds).
  [[nodiscard]] double runningNeutral(double Measures::*field, double seconds) const;
  [[nodiscard]] size_t framesOf(double seconds) const;  // at options_.fps, at least 1
  // Eye `e`'s usual similarity to its template: its running median, as runningNeutral.
  [[nodiscard]] double usualSimilarity(int e) const;
  // How far eye `e`'s last look has gone from its usual pattern (restSimilarity_)
  // towards a shut eye's, 0-1.
  [[nodiscard]] double patternGone(int e) const;
  // Eye `e`'s closure (0 open - 1 shut) from its last look.
  [[nodiscard]] double appearanceClosure(int e) const;

  ActionUnitOptions options_;
  FaceRegions initial_;
  double faceHeight_;
  int frames_ = 0;
  int closedFrames_ = 0;
  double mouthDark_ = 0.0;   // the last frame's measure of the mouth's dark opening
  double au07Before_ = 0.0;  // AU07 as the last frame's measures read it, before its own hold-off
  // The face quad's height over its width in the last frame, and how much it has
  // lately changed (addFrame: the eye windows lag such a change).
  double lastStretch_ = 1.0, stretchChange_ = 0.0;
  std::array<std::array<double, kQuantityCount>, kRegionCount> velocity_{}, sumSquares_{}, theta_{};
  Measures baseline_{}, deadZone_{}, baselineSum_{}, baselineSquares_{};
  std::deque<Measures> history_;          // the frames since the neutral ones, up to neutralSeconds
  std::deque<std::array<double, 2>> similarities_;  // the eyes' similarities in those frames
  mutable std::vector<double> scratch_;  // runningNeutral's
  std::vector<double> intensities_;
  std::array<EyeAppearance, 2> eyes_;  // left, right
  std::array<EyeLook, 2> looks_{};
  SkinPatches patches_;
  LipAppearance lipPicture_;
  LipLook lipLook_{};  // this frame's
  std::array<double, 2> restSimilarity_{};  // above it each eye looks as usual, this frame
  // The lips on the picture: their band's height the last time they were found
  // (held through frames where they are not), how many neutral frames found them,
  // and whether the picture has a say in the mouth's opening (they were found in
  // every neutral frame).
  double lipsGap_ = 0.0, lipsThick_ = 0.0;
  int lipsInNeutral_ = 0, landmarksInNeutral_ = 0;
  bool fromLips_ = false;
  bool lipsNow_ = false;  // the lips were found on this frame's picture
  bool fromLandmarks_ = false;  // every neutral frame had the landmarks
  // The brows' heights, the eyes' distance and the mouth's width over it
  // (mouthOverEyes) in the first frame with landmarks.
  struct FirstLandmarks {
    BrowHeights brows;
    std::array<BrowHeights, 2> sides;  // the subject's left brow, then right
    double eyes = 0.0, mouth = 0.0;
  };
  std::optional<FirstLandmarks> firstLandmarks_;
  Bounds firstMouth_;  // the first mouth outline's extent
  double mouthHeight_ = 1.0, eyeDistance_ = 1.0;  // its height (at least 1 px), the eye windows' first distance
  // The lips in `image` where the regions are `regions` (lengths scaled by
  // `scale`), into lipsGap_ and lipsThick_; false where none are found.
  bool readLips(const ImageF& image, const FaceRegions& regions, double scale);
  // Whether a point of the first mouth outline is in its middle third across: a
  // lip's middle.
  [[nodiscard]] bool inMouthMiddle(const Point& first) const;
};

}  // namespace facsimile::motion
