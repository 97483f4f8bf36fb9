#include "track/sinks/finishing_room_sink.h"

#include <algorithm>
#include <cstdio>
#include <utility>

#include "core/error.h"

namespace facsimile::track {

namespace {

std::string megabytes(std::uint64_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f MB", static_cast<double>(bytes) / 1e6);
  return text;
}

}  // namespace

FinishingRoomSink::FinishingRoomSink(std::string folder, FreeSpace freeSpace)
    : folder_(std::move(folder)), freeSpace_(std::move(freeSpace)), reserve_(folder_) {
  lastFree_ = freeSpace_(folder_);
  if (lastFree_ && *lastFree_ < kLeastFree)
    throw InputError("'" + folder_ + "': its disk is full (" + megabytes(*lastFree_) + " free; a track needs " +
                     megabytes(kLeastFree) + " and more)");
  reserve_.growTo(kBase + kGrowEvery * kPerFrame);
  lastFree_ = freeSpace_(folder_);
}

void FinishingRoomSink::write(const TrackedFrame& frame, StageTimes&) {
  // Ahead of the frames by kGrowEvery; a disk without room for more keeps what is held.
  if (frame.index % kGrowEvery == 0)
    reserve_.growTo(kBase + static_cast<std::uint64_t>(frame.index + kGrowEvery) * kPerFrame);
  const std::optional<std::uint64_t> free = freeSpace_(folder_);
  if (!free) return;  // a disk that does not say
  if (lastFree_ && *lastFree_ > *free) mostAFrame_ = std::max(mostAFrame_, *lastFree_ - *free);
  lastFree_ = free;
  const std::uint64_t least = std::max(kLeastFree, kFramesAhead * mostAFrame_);
  if (*free < least)
    throw InputError("'" + folder_ + "': its disk is nearly full (" + megabytes(*free) + " free, a frame takes up to " +
                     megabytes(mostAFrame_) + ")");
}

void FinishingRoomSink::finish(StageTimes&) { reserve_.release(); }

bool FinishingRoomSink::dropLastFrame() {
  reserve_.release();
  return true;
}

}  // namespace facsimile::track
