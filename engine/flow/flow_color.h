// Flow as a picture: the Middlebury colour coding (Baker et al., "A Database and
// Evaluation Methodology for Optical Flow", IJCV 2011), so our fields can be compared
// at a glance with published ones. Hue is the direction, saturation the magnitude:
// zero flow is white, +u (rightwards) red, -u cyan, +v (downwards) yellow, -v blue.
#pragma once

#include "core/image.h"

namespace facsimile::flow {

// A 2-channel flow field as 3-channel BGR 0..255 (the order io::saveImage expects).
// Magnitudes are divided by `maxMagnitude`; 0 means the largest magnitude of a known
// pixel in the field (at least 1e-6). Pixels beyond it are drawn at full saturation,
// darkened to 75%. Pixels with no flow to draw are black, as in the reference: those
// with a NaN component and those carrying Middlebury's unknown-flow marker (|u| or |v|
// above 1e9, infinities included; see isKnownFlow in metrics.h), which also take no
// part in the automatic scale.
// Throws InputError if `flow` has not 2 channels or maxMagnitude is negative / NaN.
ImageF flowToColor(const ImageF& flow, float maxMagnitude = 0.0f);

}  // namespace facsimile::flow
