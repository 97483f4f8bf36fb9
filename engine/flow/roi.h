// A region of interest for the flow: the tracker only reads the flow inside the
// face's regions (paper §4.3-4.4), so the loop computes it on the face's bounding
// box plus a margin and places the result into a full-size field, NaN outside (the
// region fits skip non-finite flow, motion/fit.cpp).
//
// Only the finest kRoiLevels pyramid levels are cropped: the coarser ones cover the
// whole frame, as without a region — they are a sixteenth of the pixels, and a crop
// there cut what matters most: at 1/8 scale the band-pass reaches 80 px and 18
// propagation steps 144 px, so with every level cropped a 40-px margin let a 5-px
// brow raise read as 11 px at the forehead (1.8% of the face's pixels off by more
// than 0.5 px on the synthetic surprise). On the cropped levels the correlation
// window and search and stage 2 see a replicated crop edge instead of the image
// beyond it (the band-pass does not: it is the whole level's there, computed on the
// region alone); kRoiMargin keeps that small inside the box
// (tests/gpu/flow_slots_test.cpp pins the numbers). The crop's origin is even at
// every cropped level, so each samples the same pixels as the whole frame's.
#pragma once

#include "core/image.h"
#include "flow/params.h"
#include "flow/types.h"

namespace facsimile::flow {

// Pixels [x, x + width) × [y, y + height) of a frame.
struct Roi {
  int x = 0, y = 0, width = 0, height = 0;
  bool operator==(const Roi&) const = default;
  [[nodiscard]] bool contains(double px, double py) const {
    return px >= x && py >= y && px < x + width && py < y + height;
  }
};

// An axis-aligned box in frame pixels (floating point, as region outlines are).
struct Box {
  double minX, minY, maxX, maxY;
};

// Pyramid levels a region of interest crops (the finest ones).
constexpr int kRoiLevels = 2;

// The margin around the box that keeps the crop edge's influence on the flow inside
// the box negligible. Measured on the synthetic surprise (60 frames, the face quad
// of frame 1 as the box, both flows of every frame): 24 px — mean 4e-6, max 0.003
// px off the whole frame's flow; 16 px — max 1.96 px where the jaw drops 12 px
// towards the crop's bottom edge. Motion the region has to follow before it is
// moved (the tracker's re-anchoring distance) comes on top: the caller adds it.
constexpr int kRoiMargin = 24;

Roi wholeFrame(int width, int height);

// The region `roi` of a width×height frame covers at pyramid level `level`: its
// crop at levels below kRoiLevels (origin halved, size as pyramidSizes gives it), the
// whole level above.
Roi levelRoi(const Roi& roi, int width, int height, int level);
// The smallest side a region may have: the cropped levels must fit the band-pass
// kernel and the correlation window plus search.
int minimumRoiSide(const FlowParams& params);

// The ROI of a width×height frame that holds `box` grown by `margin` on each side:
// origin rounded down to a multiple of 2^(kRoiLevels-1), clamped to the frame, and
// grown to minimumRoiSide(params) a side where the frame allows. Throws InputError for a box that is not finite or lies outside the frame.
Roi roiAround(const Box& box, int margin, int width, int height, const FlowParams& params);

// Throws InputError unless `roi` lies inside a width×height frame, its origin is a
// multiple of 2^(kRoiLevels-1) and each side is at least minimumRoiSide(params).
void checkRoi(const Roi& roi, int width, int height, const FlowParams& params);

// The pixels of `roi` (single-channel or not), into `out` (reused when it has the shape).
void cropImage(const ImageF& image, const Roi& roi, ImageF& out);

// A flow computed on the crop `roi` of a width×height frame, into a full-size field:
// the crop's values inside, NaN outside (flow and covariance; an empty covariance
// stays empty). `full` is reused when it has the shape.
void placeField(const FlowField& cropped, const Roi& roi, int width, int height, FlowField& full);

}  // namespace facsimile::flow
