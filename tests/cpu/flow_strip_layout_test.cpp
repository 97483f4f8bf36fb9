// How the block stages' dispatches cover a level (flow/strip_layout.h): every pixel
// in exactly one block, strips as even as the height allows, small levels cut into
// enough blocks for every thread, strips of an even height where a stage asks, and
// dispatches wider than the device's group count folded into rows of groups.
#include "flow/strip_layout.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <thread>

namespace facsimile::flow::gpu {
namespace {

void expectCovers(const StripDispatch& d, int width, int height, int block) {
  const shader::StripLayout& s = d.layout;
  // Every column and row inside one block and one strip, no block wholly outside.
  EXPECT_GE(s.columns * block, width);
  EXPECT_LT((s.columns - 1) * block, width);
  EXPECT_GE(s.strips * s.rows, height);
  EXPECT_LT((s.strips - 1) * s.rows, height);
  // Enough invocations for every block, in as few rows of the dispatch as needed.
  const uint64_t blocks = static_cast<uint64_t>(s.columns) * s.strips;
  EXPECT_GE(static_cast<uint64_t>(d.threadsX) * d.threadsY, blocks);
  EXPECT_LT(static_cast<uint64_t>(d.threadsX) * (d.threadsY - 1), blocks);
}

TEST(StripLayout, CoversEveryLevelOfTheTrackedPyramid) {
  for (auto [w, h] : {std::pair{440, 330}, {287, 292}, {144, 146}, {110, 83}, {55, 42}, {3, 2}, {1, 1}})
    for (int block : {4, 8, 16}) {
      SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + " block " + std::to_string(block));
      expectCovers(planStrips(w, h, block, 64, 8, 65535), w, h, block);
    }
}

TEST(StripLayout, StripsAreEven) {
  // 292 rows in strips of at most 64: five of 59 (the last 56), not four of 64 and one of 36.
  const StripDispatch d = planStrips(287, 292, 16, 64, 8, 65535);
  EXPECT_EQ(d.layout.strips, 5);
  EXPECT_EQ(d.layout.rows, 59);
  EXPECT_EQ(d.layout.columns, 18);
}

TEST(StripLayout, StripsCanStartOnEvenRowsOnly) {
  // Stage 1 computes rows in pairs: the 59 rows a strip would have become 60, and
  // every level still covered, by strips of an even height.
  const StripDispatch d = planStrips(287, 292, 16, 64, 8, 65535, 2);
  EXPECT_EQ(d.layout.rows, 60);
  EXPECT_EQ(d.layout.strips, 5);
  for (auto [w, h] : {std::pair{440, 330}, {144, 146}, {110, 83}, {55, 42}, {37, 19}, {3, 1}}) {
    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
    const StripDispatch pairs = planStrips(w, h, 16, 32, 8, 65535, 2);
    EXPECT_EQ(pairs.layout.rows % 2, 0);
    expectCovers(pairs, w, h, 16);
  }
}

TEST(StripLayout, SmallLevelsAreCutIntoEnoughBlocks) {
  // 55×42 in 16-column blocks: 4 columns; 16 strips would reach the target, 5 of 9
  // rows is as fine as 8-row strips allow.
  const StripDispatch small = planStrips(55, 42, 16, 64, 8, 65535);
  EXPECT_EQ(small.layout.columns, 4);
  EXPECT_EQ(small.layout.strips, 5);
  EXPECT_EQ(small.layout.rows, 9);
  // A level wide enough for the target keeps its tallest strips.
  const StripDispatch wide = planStrips(2048, 64, 16, 64, 8, 65535);
  EXPECT_EQ(wide.layout.strips, 1);
  EXPECT_GE(wide.layout.columns * wide.layout.strips, kStripTarget);
  // minRows larger than the level: one strip.
  EXPECT_EQ(planStrips(16, 10, 16, 64, 16, 65535).layout.strips, 1);
}

TEST(StripLayout, OnLavapipeTheBusiestThreadHasTheFewestRows) {
  // Stage 2 on the tracked pyramid's coarsest level, 55×41 (4 columns of 16): five
  // strips of 9 rows are 20 blocks, three workgroups, one a thread and the third (the
  // last strip, 5 rows) after one of them; four of 11 are two workgroups, one a thread.
  const HostSplit two{2, 6};
  const StripDispatch even = planStrips(55, 41, 16, 64, 8, 65535, 1, two);
  EXPECT_EQ(even.layout.strips, 4);
  EXPECT_EQ(even.layout.rows, 11);
  EXPECT_DOUBLE_EQ(busiestThreadRows(even, 41, two), 11 + 6);
  const StripDispatch gpu = planStrips(55, 41, 16, 64, 8, 65535);
  EXPECT_EQ(gpu.layout.strips, 5);
  EXPECT_DOUBLE_EQ(busiestThreadRows(gpu, 41, two), (9 + 6) + (5 + 6));
  // Never a busier thread than the GPU's plan would give, every level still covered.
  for (auto [w, h] : {std::pair{440, 330}, {290, 294}, {145, 147}, {110, 83}, {55, 42}, {28, 21}, {3, 2}})
    for (int threads : {2, 3, 4, 16})
      for (int multiple : {1, 2}) {
        SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + ", " + std::to_string(threads) + " threads");
        const HostSplit split{threads, 6};
        const StripDispatch d = planStrips(w, h, 16, 64, 8, 65535, multiple, split);
        expectCovers(d, w, h, 16);
        EXPECT_EQ(d.layout.rows % multiple, 0);
        EXPECT_LE(busiestThreadRows(d, h, split), busiestThreadRows(planStrips(w, h, 16, 64, 8, 65535, multiple), h, split));
      }
}

TEST(StripLayout, LavapipeThreadsFollowLpNumThreads) {
  const char* before = std::getenv("LP_NUM_THREADS");
  const std::string saved = before ? before : "";
  ::setenv("LP_NUM_THREADS", "3", 1);
  EXPECT_EQ(lavapipeThreads(), 3);
  ::setenv("LP_NUM_THREADS", "99", 1);
  EXPECT_EQ(lavapipeThreads(), 16);
  ::setenv("LP_NUM_THREADS", "0", 1);
  EXPECT_EQ(lavapipeThreads(), 0);
  // Unset or unreadable: one a core, none on a single core, as llvmpipe counts them.
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  const int perCore = cores > 1 ? std::min(cores, 16) : 0;
  ::setenv("LP_NUM_THREADS", "two", 1);
  EXPECT_EQ(lavapipeThreads(), perCore);
  ::unsetenv("LP_NUM_THREADS");
  EXPECT_EQ(lavapipeThreads(), perCore);
  if (before) ::setenv("LP_NUM_THREADS", saved.c_str(), 1);
}

TEST(StripLayout, FoldsDispatchesWiderThanTheDevice) {
  // 32768 columns of 1-px blocks by 64 strips with a limit of 1024 groups of 8.
  const StripDispatch d = planStrips(32768, 64 * 64, 1, 64, 64, 1024);
  EXPECT_EQ(d.threadsX, 1024u * shader::kStripGroup);
  EXPECT_EQ(d.threadsY, 256u);
  expectCovers(d, 32768, 64 * 64, 1);
}

}  // namespace
}  // namespace facsimile::flow::gpu
