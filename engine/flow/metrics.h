// Numbers that say how good a flow field is: endpoint error against ground truth
// (Baker et al. 2011), image differences for CPU/GPU parity tests, and summary
// statistics for logs and sanity checks.
//
// Unknown flow: Middlebury ground truth marks pixels whose motion is not known
// (occluded, outside the scene) with |u| or |v| above 1e9 (the reference code's
// UNKNOWN_FLOW_THRESH). meanEndpointError and flowStats skip those pixels (and
// flowToColor paints them black). Infinities are markers too; NaN is not, so a field
// gone wrong still shows as NaN instead of vanishing.
#pragma once

#include <cmath>

#include "core/image.h"

namespace facsimile::flow {

constexpr float kUnknownFlowThreshold = 1e9f;

// False for Middlebury's unknown-flow marker: |u| or |v| above kUnknownFlowThreshold.
inline bool isKnownFlow(float u, float v) {
  return !(std::abs(u) > kUnknownFlowThreshold || std::abs(v) > kUnknownFlowThreshold);
}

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
// the image, and where the truth is known (an unknown-flow marker in `truth` drops the
// pixel; one in `flow` is an error like any other). Throws InputError if the fields
// are not 2-channel and the same size, or if the border leaves no pixel of known truth.
double meanEndpointError(const ImageF& flow, const ImageF& truth, int border = 0);

struct FlowStats {
  double meanU = 0;
  double meanV = 0;
  double meanMagnitude = 0;
};

// Means of u, v and sqrt(u² + v²) over the same interior as meanEndpointError, of the
// pixels whose flow is known. Throws InputError if `flow` is not 2-channel or the
// border leaves no pixel of known flow.
FlowStats flowStats(const ImageF& flow, int border = 0);

}  // namespace facsimile::flow
