// How a block stage's dispatch covers a level (the band-pass, the pyramid, stage 1
// and stage 2; flow_shared.h's StripLayout, shaders/compute/flow_strip.glsl).
//
// lavapipe runs a workgroup of 8 invocations as one SIMD batch and hands each of its
// threads (one per core) one contiguous run of the dispatch's workgroups. So a level
// is cut into blocks that cost the same, numbered so that every batch is full, and
// into enough strips that every thread gets a fair share even on a small pyramid
// level: a 144×146 level as 2×3 workgroups of 16×64-pixel blocks kept one thread on
// three full strips while the other had two short ones and a batch with one lane.
#pragma once

#include <cstdint>

#include "compute/flow_shared.h"

namespace facsimile::flow::gpu {

struct StripDispatch {
  shader::StripLayout layout;
  // Invocations along the dispatch's x and y (y > 1 only past maxGroupsX groups).
  uint32_t threadsX = 0, threadsY = 0;
};

// Blocks `block` columns wide across `width`; strips of at most `maxRows` rows, cut
// finer (down to `minRows`) until there are kStripTarget blocks, and as even as the
// height allows, each a multiple of `rowMultiple` rows (the last may have fewer).
// `maxGroupsX`: the device's workgroup count limit along x.
StripDispatch planStrips(int width, int height, int block, int maxRows, int minRows, uint32_t maxGroupsX,
                         int rowMultiple = 1);

// Blocks a level is cut into at least, where its height allows: eight full batches,
// four for each of two threads.
constexpr int kStripTarget = 64;

}  // namespace facsimile::flow::gpu
