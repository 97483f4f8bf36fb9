// An eye's state read from its picture (issue 19), not from its tracked outline.
//
// A lid closes in two or three frames, faster than a flow can follow, and as it
// closes it hides the very texture the eye's flow tracks: on real webcam video the
// eye quads of §4.4 never shrank through a blink, and through a two-second closure
// they read as opened wider. The picture says it plainly: the open eye's pattern —
// the dark iris between the bright sclera, the lids' edges — is gone, and skin with
// one lash line is there instead.
//
// So each eye is looked at in a window that moves rigidly with the face (the eye's
// first quad carried by the face's corners, feature_window.h), and compared with its
// own open appearance, the mean of its windows over the neutral frames:
//  - similarity: the normalised cross-correlation (NCC) of the window with that
//    template, ~0.95 open, ~0.3 shut on a 400×300 webcam's 12-px eyes;
//  - openness: the vertical scale of the template that matches the window best
//    (the template squashed or stretched about the eye's middle line, shifted up
//    or down a little), ~1 open, ~0.5 shut, above 1 opened wider — it tells a
//    closing eye from one opened wider, which both lower the similarity;
//  - the upper lid's rise: how far the window's upper rows — the lid's margin, the
//    eye's strongest edge there — have moved up against their neutral picture,
//    found in the profile of the eye's middle columns. A lid raised (AU05) moves
//    it; a brow raised stretches the lid's skin above it but leaves the margin
//    where it was (the closed loop's AU01: 0.004 of a quad's height, AU05 0.12),
//    which the eye quads' flow, following that skin, does not tell apart.
// The window follows the eye slowly (feature_window.h), not while it is closing. An
// eye that does not look as at rest where the window is, but does a little further
// off (a face quad that mis-tracks a head turn leaves the window behind an open
// eye), is read there: an open eye, not a closure.
#pragma once

#include <utility>
#include <vector>

#include "core/image.h"
#include "motion/feature_window.h"
#include "motion/region_pixels.h"

namespace facsimile::motion {

// One frame's look at one eye.
struct EyeLook {
  double similarity = 1.0;  // NCC with the open template at the window's offset
  double openness = 1.0;    // the template's best vertical scale (1 at rest)
  double match = 1.0;       // the NCC at that scale
  double lidRise = 0.0;     // the upper lid's margin risen (down negative), in the eye's first quad heights
};

class EyeAppearance {
 public:
  // `faceAtStart` and `eyeAtStart`: the face's and the eye's quads in the frame the
  // track starts from (the estimator's initial regions).
  EyeAppearance(const std::vector<Point>& faceAtStart, const std::vector<Point>& eyeAtStart);

  // A neutral frame (the eye open, at rest): its window joins the template.
  void learn(const ImageF& image, const std::vector<Point>& face);
  // Ends the neutral frames: the template, and the similarity's neutral mean and
  // spread (each neutral window against the template of the others).
  void finishLearning();
  [[nodiscard]] bool learnt() const { return window_.learnt(); }

  // The eye in `image` (the working image) where the face's quad is now `face`;
  // moves the window's offset as above. Before finishLearning(): a look at rest.
  // `followRate`: how far the window follows its eye this frame (FeatureWindow::follow).
  EyeLook look(const ImageF& image, const std::vector<Point>& face, double followRate = FeatureWindow::kFollowRate);

  [[nodiscard]] double neutralSimilarity() const { return window_.neutralSimilarity(); }
  [[nodiscard]] double similaritySpread() const { return window_.similaritySpread(); }
  // The window's offset from where the face carries it, in start-frame pixels.
  [[nodiscard]] Point offset() const { return window_.offset(); }
  // The window's centre where the face's quad is now `face` (the eye, as far as the
  // window has followed it), and where it was in the start frame.
  [[nodiscard]] Point centre(const std::vector<Point>& face) const;
  [[nodiscard]] Point centreAtStart() const { return startCentre_; }

 private:
  // The best scale for `now`, the window's centre part normalised.
  [[nodiscard]] EyeLook scaleMatch(const std::vector<float>& now) const;
  void scaleTemplates();  // scaled_, from the window's template
  // The upper lid's rise against the lower in `now` (a normalised part), against the
  // neutral profile; `stretch`: the window's height over its width, as carried.
  [[nodiscard]] double lidRise(const std::vector<float>& now, double stretch) const;

  std::vector<Point> faceAtStart_;
  FeatureWindow window_;
  Point startCentre_;
  struct Scaled {
    double scale;
    std::vector<float> pattern;  // the template at that scale (its best shift kept apart), normalised
  };
  std::vector<Scaled> scaled_;   // every scale and shift scaleMatch tries
  std::vector<double> neutralProfile_;  // the template's rows, over the eye's middle columns
  double quadHeight_ = 1.0;             // the eye's first quad's height, in the window's rows
};

}  // namespace facsimile::motion
