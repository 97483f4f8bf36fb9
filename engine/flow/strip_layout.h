// How a block stage's dispatch covers a level (the band-pass, the pyramid, stage 1
// and stage 2; flow_shared.h's StripLayout, shaders/compute/flow_strip.glsl).
//
// lavapipe runs a workgroup of 8 invocations as one SIMD batch, which lasts as long
// as its slowest lane, and hands each of its threads (one per core) one contiguous
// run of ⌊G / threads⌋ of the dispatch's G workgroups, the remainder one at a time to
// whichever thread is free: a dispatch lasts as long as its busiest thread, and one
// thread may wait for the other through most of it. So on lavapipe (HostSplit) the
// strips are the count that makes the busiest thread's rows fewest: stage 2 on a
// 55×41 level cut into five 9-row strips is three workgroups, the third after one
// of the others, where four 11-row strips are two, one a thread (26 rows of work
// for the busiest thread, with the fused steps' lead, against 17). On small frames,
// whose levels are all like that, the flow got 14% faster (bench flow --size
// 176x132, its time against DIS's in the same run, three runs each way).
// On a GPU, whose scheduler hands workgroups out as its cores free up, a level is cut
// into at least kStripTarget blocks, as evenly as the height allows.
#pragma once

#include <cstdint>

#include "compute/flow_shared.h"

namespace facsimile::flow::gpu {

struct StripDispatch {
  shader::StripLayout layout;
  // Invocations along the dispatch's x and y (y > 1 only past maxGroupsX groups).
  uint32_t threadsX = 0, threadsY = 0;
};

// How the device shares a dispatch's workgroups out: lavapipe's `threads` compute
// threads as above (0 or 1: a GPU, or a lavapipe without threads), and the rows an
// invocation of the stage works through before its strip's first (its halo: the
// band-pass's blur ahead, stage 1's window and search, stage 2's fused steps).
struct HostSplit {
  int threads = 0;
  int leadRows = 0;
};

// Blocks `block` columns wide across `width`; strips of at most `maxRows` rows and
// at least `minRows` (where the height allows), each a multiple of `rowMultiple` rows
// (the last may have fewer), as even as the height allows. How many: with
// split.threads > 1, the count whose busiest thread (busiestThreadRows) is least,
// then the fewer rows in all, then the fewer strips; otherwise enough for
// kStripTarget blocks. `maxGroupsX`: the device's workgroup count limit along x.
StripDispatch planStrips(int width, int height, int block, int maxRows, int minRows, uint32_t maxGroupsX,
                         int rowMultiple = 1, const HostSplit& split = {});

// The rows (each with the split's lead) that lavapipe's busiest thread works through
// for dispatch `d` over a level `height` rows high: each workgroup as many as its
// tallest strip's, the threads' runs as lavapipe hands them out.
double busiestThreadRows(const StripDispatch& d, int height, const HostSplit& split);

// lavapipe's compute threads: LP_NUM_THREADS where set, else one a core (at most 16).
int lavapipeThreads();

// Blocks a level is cut into at least on a GPU, where its height allows.
constexpr int kStripTarget = 64;

}  // namespace facsimile::flow::gpu
