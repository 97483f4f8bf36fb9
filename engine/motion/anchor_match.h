// Whether the flow from the anchor frame still explains the current frame
// (DESIGN §2, drift): the anchor's face pixels, carried by that flow, should land on
// the same grey levels in the current frame. An expression moves skin, but the flow
// follows it, so the warped anchor still matches; a head turned away, a motion the
// pyramid cannot follow, or a new face after an unseen cut does not. Unlike the face
// model's residual, this does not grow with the expression (the generic face's AU
// motion spreads over most of the skin, and the planar model cannot explain it).
#pragma once

#include <span>
#include <vector>

#include "core/image.h"
#include "motion/region_pixels.h"

namespace facsimile::motion {

// Median of |anchor(x) - current(x + u(x))| over the polygon's pixels (grey levels;
// current sampled bilinearly), pixels with non-finite flow or landing outside the
// frame left out. NaN when no pixel is usable.
double anchorMismatch(const ImageF& anchor, const ImageF& current, const ImageF& fromAnchor,
                      const std::vector<Point>& polygon);

// anchorMismatch in pieces, for a caller that spreads the pixels over threads (the
// median does not depend on their order): the differences at `pixels` appended to
// `out`, and their median, which reorders them (NaN when there are none).
void appendAnchorDifferences(const ImageF& anchor, const ImageF& current, const ImageF& fromAnchor,
                             std::span<const Pixel> pixels, std::vector<float>& out);
double medianDifference(std::vector<float>& differences);

}  // namespace facsimile::motion
