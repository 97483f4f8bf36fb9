// Room on the output's disk (issue 21): io::DiskReserve holds allocated blocks in a
// file no one can see and gives them back; track's FinishingRoomSink stops a run at a
// whole frame while the disk still has room, and refuses a disk that is full already.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "core/error.h"
#include "io/disk_reserve.h"
#include "track/sinks/finishing_room_sink.h"

namespace facsimile {
namespace {

namespace fs = std::filesystem;

class Folder {
 public:
  Folder() : path_(fs::temp_directory_path() / ("facsimile-disk-room-" + std::to_string(::getpid()))) {
    fs::create_directories(path_);
  }
  ~Folder() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  [[nodiscard]] std::string path() const { return path_.string(); }

 private:
  fs::path path_;
};

TEST(DiskReserve, HoldsBlocksNoOneSeesAndGivesThemBack) {
  Folder folder;
  constexpr std::uint64_t kBytes = 64u << 20;
  const std::uint64_t before = io::freeBytes(folder.path()).value_or(0);
  ASSERT_GT(before, 4 * kBytes) << "the test needs room on " << folder.path();
  io::DiskReserve reserve(folder.path());
  EXPECT_EQ(reserve.size(), 0u);
  ASSERT_TRUE(reserve.growTo(kBytes));
  EXPECT_EQ(reserve.size(), kBytes);
  // Other writers share the disk: three quarters of it, either way.
  EXPECT_LT(io::freeBytes(folder.path()).value_or(0), before - kBytes * 3 / 4) << "the blocks are allocated, not sparse";
  EXPECT_TRUE(fs::is_empty(folder.path())) << "the reserve has no name";
  EXPECT_TRUE(reserve.growTo(kBytes / 2)) << "asking for less than it holds keeps it";
  EXPECT_EQ(reserve.size(), kBytes);
  reserve.release();
  EXPECT_EQ(reserve.size(), 0u);
  EXPECT_GT(io::freeBytes(folder.path()).value_or(0), before - kBytes / 4);
  EXPECT_FALSE(reserve.growTo(kBytes)) << "released for good";
}

TEST(DiskReserve, AFolderThatCannotHoldItLeavesItEmpty) {
  io::DiskReserve reserve("/nonexistent/folder");
  EXPECT_FALSE(reserve.growTo(1 << 20));
  EXPECT_EQ(reserve.size(), 0u);
}

// A disk whose free bytes the test lowers frame by frame.
struct FillingDisk {
  std::uint64_t free;
  std::uint64_t perFrame;
};

TEST(FinishingRoom, StopsTheRunWhileTheDiskHasRoomForAFewFrames) {
  Folder folder;
  auto disk = std::make_shared<FillingDisk>(FillingDisk{10'000'000, 300'000});
  track::FinishingRoomSink sink(folder.path(), [disk](const std::string&) { return std::optional<std::uint64_t>(disk->free); });
  EXPECT_GT(sink.reserved(), track::FinishingRoomSink::kBase) << "room for what the files write at the end";
  track::StageTimes times;
  int stoppedAt = 0;
  for (int frame = 1; frame <= 40 && !stoppedAt; ++frame) {
    disk->free -= disk->perFrame;
    track::TrackedFrame tracked;
    tracked.index = frame;
    try {
      sink.write(tracked, times);
    } catch (const InputError& e) {
      stoppedAt = frame;
      const std::string what = e.what();
      EXPECT_NE(what.find("'" + folder.path() + "': its disk is nearly full"), std::string::npos) << what;
      EXPECT_NE(what.find("a frame takes up to 0.3 MB"), std::string::npos) << what;
    }
  }
  // Stops below eight frames' worth (2.4 MB): at 2.2 MB free, frame 26.
  EXPECT_EQ(stoppedAt, 26);
  EXPECT_TRUE(sink.dropLastFrame()) << "nothing of the frame to take back";
  EXPECT_EQ(sink.reserved(), 0u) << "the room goes back before the other files finish";
  sink.finish(times);
}

TEST(FinishingRoom, RefusesADiskThatIsFullAlready) {
  Folder folder;
  try {
    track::FinishingRoomSink sink(folder.path(), [](const std::string&) { return std::optional<std::uint64_t>(1'500'000); });
    ADD_FAILURE() << "a disk with 1.5 MB free should be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("its disk is full (1.5 MB free"), std::string::npos) << e.what();
  }
  EXPECT_THROW(track::FinishingRoomSink(folder.path(), [](const std::string&) { return std::optional<std::uint64_t>(0); }),
               InputError);
  // A disk that does not say is not refused, nor is its run stopped.
  track::FinishingRoomSink silent(folder.path(), [](const std::string&) { return std::optional<std::uint64_t>(); });
  track::StageTimes times;
  track::TrackedFrame frame;
  frame.index = 1;
  EXPECT_NO_THROW(silent.write(frame, times));
}

}  // namespace
}  // namespace facsimile
