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
// first quad carried by the affine map of the face's corners, so the lids' own
// motion does not move it), one sample per working-image pixel, and compared with
// its own open appearance: the mean of its windows over the neutral frames.
//  - similarity: the normalised cross-correlation (NCC) of the window with that
//    template, ~0.95 open, ~0.3 shut on a 400×300 webcam's 12-px eyes;
//  - openness: the vertical scale of the template that matches the window best
//    (the template squashed or stretched about the eye's middle line, shifted up
//    or down a little), ~1 open, ~0.5 shut, above 1 opened wider — it tells a
//    closing eye from one opened wider, which both lower the similarity.
// The window follows the eye slowly: where the template matches best a pixel or two
// away, with the match as good as at rest, the window's offset moves a third of the
// way there (a head turn the face's corners carry imperfectly, the face quad's slow
// drift), but not while the eye is closing — a blink is over before the offset has
// moved.
#pragma once

#include <utility>
#include <vector>

#include "core/image.h"
#include "motion/region_pixels.h"

namespace facsimile::motion {

// One frame's look at one eye.
struct EyeLook {
  double similarity = 1.0;  // NCC with the open template at the window's offset
  double openness = 1.0;    // the template's best vertical scale (1 at rest)
  double match = 1.0;       // the NCC at that scale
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
  [[nodiscard]] bool learnt() const { return !template_.empty(); }

  // The eye in `image` (the working image) where the face's quad is now `face`;
  // moves the window's offset as above. Before finishLearning(): a look at rest.
  EyeLook look(const ImageF& image, const std::vector<Point>& face);

  [[nodiscard]] double neutralSimilarity() const { return neutralSimilarity_; }
  [[nodiscard]] double similaritySpread() const { return similaritySpread_; }
  // The window's offset from where the face carries it, in start-frame pixels.
  [[nodiscard]] Point offset() const { return offset_; }

  // The window's samples (rows() × columns(), row-major) at its offset, with
  // kSearch more on every side.
  [[nodiscard]] std::vector<float> window(const ImageF& image, const std::vector<Point>& face) const;
  [[nodiscard]] int columns() const { return columns_; }
  [[nodiscard]] int rows() const { return rows_; }
  static constexpr int kSearch = 2;

 private:
  // NCC of the template with the window's samples shifted by (dx, dy).
  [[nodiscard]] double similarityAt(const std::vector<float>& samples, int dx, int dy) const;
  // The best scale for `now`, the window's centre part normalised.
  [[nodiscard]] EyeLook scaleMatch(const std::vector<float>& now) const;
  void scaleTemplates();  // scaled_, from template_

  std::vector<Point> faceAtStart_;
  Point origin_{};  // the window's top-left in the start frame
  int columns_ = 0, rows_ = 0;
  Point offset_{};
  std::vector<std::vector<float>> neutralWindows_;
  std::vector<float> template_;  // zero mean, unit norm; empty until learnt
  struct Scaled {
    double scale;
    std::vector<float> pattern;  // the template at that scale (its best shift kept apart), normalised
  };
  std::vector<Scaled> scaled_;   // every scale and shift scaleMatch tries
  double neutralSimilarity_ = 1.0, similaritySpread_ = 0.0;
};

}  // namespace facsimile::motion
