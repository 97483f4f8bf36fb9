// The first of a folder's sinks, writing no file: it keeps the output's disk from
// filling under the others. A write that fails part-way leaves a video that cannot
// be finished (its encoder's lost packets) and no room to write what the files need
// at the end, so this sink
//  - stops the run at a whole frame while the disk still has room for a few more
//    frames (its write throws before the others are given the frame), and
//  - keeps room for finishing the files (io::DiskReserve): a base for what is written
//    only at the end (the glTF's mesh and texture, aus.png) and a share a frame (the
//    glTF's keyframes, the videos' index entries), given back when the run stops or
//    the files are finished, before any of the others finishes.
// Issue 21: Megamind into an 8 MB tmpfs left overlay.mp4 unfinishable, into a 3 MB
// one every video and animation.glb.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "io/disk_reserve.h"
#include "track/track_sink.h"

namespace facsimile::track {

class FinishingRoomSink final : public TrackSink {
 public:
  // Measured on cap13_edit2's and Megamind's outputs: animation.glb 0.8 MB before its
  // keyframes and aus.png up to 0.3 MB (the base leaves room for a fitted face's
  // larger texture); ~300 bytes a frame of keyframes and ~40 of the three videos'
  // indices.
  static constexpr std::uint64_t kBase = 4'000'000;
  static constexpr std::uint64_t kPerFrame = 512;
  static constexpr int kGrowEvery = 256;  // frames between allocations
  // The run stops when the disk has less free than this, or than kFramesAhead times
  // the most one frame took (the videos' packets of an HD frame, queued to their
  // encoders, land later).
  static constexpr std::uint64_t kLeastFree = 2'000'000;
  static constexpr std::uint64_t kFramesAhead = 8;

  // The disk's free bytes (io::freeBytes; a test's own disk).
  using FreeSpace = std::function<std::optional<std::uint64_t>(const std::string& folder)>;
  // InputError "'FOLDER': its disk is full (...)" where it has less than kLeastFree.
  explicit FinishingRoomSink(std::string folder, FreeSpace freeSpace = io::freeBytes);
  // InputError "'FOLDER': its disk is nearly full (...)" when it is.
  void write(const TrackedFrame& frame, StageTimes& times) override;
  void finish(StageTimes& times) override;
  // Gives the room back: nothing of the frame is here to take back.
  bool dropLastFrame() override;
  [[nodiscard]] std::vector<std::string> files() const override { return {}; }
  [[nodiscard]] std::uint64_t reserved() const { return reserve_.size(); }

 private:
  std::string folder_;
  FreeSpace freeSpace_;
  io::DiskReserve reserve_;
  std::optional<std::uint64_t> lastFree_;  // the disk's free bytes at the frame before
  std::uint64_t mostAFrame_ = 0;
};

}  // namespace facsimile::track
