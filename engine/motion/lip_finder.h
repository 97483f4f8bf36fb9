// The lips found on the image (issue 19: features placed on what the image shows).
//
// The face cascade's box says where a mouth should be by proportion, and the smile
// cascade finds one only now and then; placed by proportion, the mouth outline on a
// 400×300 webcam video was wider than the lips (its corners 0.14 inter-ocular
// distances, IOD, from the lip corners that an independent landmark detector finds)
// and reached down to the chin crease. Where the lips meet is the lower face's
// darkest horizontal line, in any light and any skin: a valley, darker than the
// rows a lip's thickness above and below it. So the valley's strongest row over
// the middle columns is the lip line, and walking out along it each way while it
// stays dark (a row up or down a column, as a smile curves it) finds the corners —
// on that video within 0.02 IOD of the landmarks' (scripts/eval/evaluate.py). Lip
// colour was tried first and found the philtrum's shading and a cheek with the
// lips: a webcam's skin is nearly as red as its lips.
//
// In each tracked frame the same search says whether the lips are parted: the dark
// band round the line — the line's shadow with the lips together, the gap between
// them parted — grows as they part (action_units.h), looked for near the tracked
// outline's middle. Lips parted by more than twice the valley's reach (a lip's
// thickness), or parted on their teeth (brighter than the lips: no valley between
// them), leave no valley there, and no lips are found; the estimator then reads
// them as parted.
#pragma once

#include <opencv2/core.hpp>
#include <limits>
#include <optional>
#include <vector>

#include "core/image.h"
#include "motion/region_pixels.h"

namespace facsimile::motion {

struct LipBox {
  double left = 0, right = 0;  // the corners' x
  double cornerY = 0;          // their mean y
  double top = 0, bottom = 0;  // the lips' outer edges, by the mouth's proportions round the line
  double darkRows = 0;         // the dark band's height over the middle columns (px, to a fraction): the line, or the gap of parted lips
  double lipRows = 0;          // the lips' darkness round the line there (px, to a fraction): thinner when pressed
};

// The lips in `frame` (8-bit grey, BGR or BGRA, or a float grey image on 0-255)
// for the face in `face` (a cascade's box: brow to chin, cheek to cheek); none where
// no line of a mouth's width stands out.
// With `nearY` (image rows), the line is looked for within two lips' thickness of it.
std::optional<LipBox> findLips(const cv::Mat& frame, const cv::Rect& face,
                               double nearY = std::numeric_limits<double>::quiet_NaN());
// The same in a tracked frame: `image` a working image (grey, 0-255), the face's box
// from its tracked quad (anthropometric.h's faceBoxOf).
std::optional<LipBox> findLips(const ImageF& image, const std::vector<Point>& faceQuad,
                               double nearY = std::numeric_limits<double>::quiet_NaN());

// How tall the mouth's dark opening is (px) where the tracked `outline` (any order)
// is now: over the middle quarter of its width, the rows darker than kOpeningDark of
// the cheeks beside it, run together up and down from the darkest row near its
// middle — the line of closed lips, the gap of parted ones, the whole mouth's inside
// when the jaw is pulled wide open (AU27), which a tracked outline, losing the
// stretched lips, follows only to AU26's opening. None where the mouth or its cheeks
// leave the image.
std::optional<double> darkOpening(const ImageF& image, const std::vector<Point>& outline);
inline constexpr double kOpeningDark = 0.55;

// The mouth outline on those lips, in anthropometric.h's mouthOutline order: the
// corners, the upper lip's bow (its middle a little under its peaks), the lower lip
// (its middle point lowest).
std::vector<Point> lipOutline(const LipBox& lips);

}  // namespace facsimile::motion
