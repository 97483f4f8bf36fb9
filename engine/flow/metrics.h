// Numbers that say how good a flow field is: endpoint error against ground truth
// (Baker et al. 2011), image differences for CPU/GPU parity tests, and summary
// statistics for logs and sanity checks.
#pragma once

#include "core/image.h"

namespace facsimile::flow {

struct Difference {
  double maxAbs = 0;
  double meanAbs = 0;
};

// |a - b| over every channel of every pixel. A NaN on either side counts as an
// infinite difference (so it can never pass a tolerance); equal infinities count 0.
// Throws Error if the shapes differ: comparing unlike images is a bug, not input.
Difference compareImages(const ImageF& a, const ImageF& b);

// Mean of |flow - truth| (the endpoint distance sqrt(du² + dv²)) over the pixels at
// least `border` pixels from every edge, where a method's window does not reach past
// the image. Throws InputError if the fields are not 2-channel and the same size, or
// if the border leaves no pixel.
double meanEndpointError(const ImageF& flow, const ImageF& truth, int border = 0);

struct FlowStats {
  double meanU = 0;
  double meanV = 0;
  double meanMagnitude = 0;
};

// Means of u, v and sqrt(u² + v²) over the same interior as meanEndpointError.
// Throws InputError if `flow` is not 2-channel or the border leaves no pixel.
FlowStats flowStats(const ImageF& flow, int border = 0);

}  // namespace facsimile::flow
