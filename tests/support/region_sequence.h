// Synthetic region-motion sequences with exact ground truth: a real face image whose
// face region moves by a planar model and whose eyes, brows and mouth move, on their
// own pixels, by their own models on top — defined exactly as the tracker reads them
// (the face model about the face quad's pixel centre, each feature's about its own).
#pragma once

#include <array>
#include <vector>

#include "core/image.h"
#include "motion/face_regions.h"

namespace facsimile::testing {

// One frame-to-frame step: the face's planar motion and each feature's own motion
// (index RegionId; the face's entry is unused).
struct RegionStep {
  motion::MotionParams face;
  std::array<motion::MotionParams, motion::kRegionCount> own{};
};

struct RegionSequence {
  std::vector<ImageF> frames;               // frames[0] is the base image
  std::vector<ImageF> flows;                // flows[t]: exact flow from frame t to t+1
  std::vector<ImageF> fromFirst;            // fromFirst[t]: exact flow from frame 0 to t+1
  std::vector<motion::FaceRegions> truth;   // truth[t]: the regions in frame t
};

// `falloff` 0: each feature's motion stops at its outline (exactly the tracker's
// model: the fits can be checked to the last digit). `falloff` > 0: it fades out
// smoothly over that many pixels around the feature, as skin does.
RegionSequence makeRegionSequence(const ImageF& base, const motion::FaceRegions& initial,
                                  const std::vector<RegionStep>& steps, double falloff = 0.0);

// Regions placed by hand on megamindFace(30) (subject's left is image right), far
// enough apart that expressionScript() never makes two features overlap (a pixel
// then belongs to one region only, as the exact flow assumes).
motion::FaceRegions megamindRegions();

// `neutral` steps at rest, then `active` steps of `expression`, then `hold` at rest;
// the head drifts and turns slowly all along.
std::vector<RegionStep> heldExpression(int neutral, int active, int hold, void (*expression)(RegionStep&));

// A 60-step script: the head turns, nods and drifts; the brows rise and fall, the
// eyes close and open, the mouth smiles and opens.
std::vector<RegionStep> expressionScript(int steps = 60);

}  // namespace facsimile::testing
