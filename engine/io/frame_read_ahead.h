// FrameReadAhead — a FrameSource read one frame ahead on a thread of its own:
// read() hands over the frame decoded while the caller worked on the one before and
// starts decoding the next, so decoding runs beside the caller's work instead of
// before it. What the source throws for a frame (InputError: unreadable, a frame
// that changes size) comes out of the read() that asks for that frame, as it would
// from FrameSource, so a caller that stops there has handled every frame before it.
#pragma once

#include <future>
#include <utility>
#include <opencv2/core.hpp>

#include "core/image.h"
#include "core/worker.h"
#include "io/frame_source.h"

namespace facsimile::io {

class FrameReadAhead {
 public:
  explicit FrameReadAhead(FrameSource& source) : source_(&source) {}
  FrameReadAhead(const FrameReadAhead&) = delete;
  FrameReadAhead& operator=(const FrameReadAhead&) = delete;

  // The next frame; false at the end of the sequence. The images are the reader's
  // own, never written again once handed over; what `colour` and `gray` held is
  // taken in exchange and the frame after is decoded into it (a video's frames are
  // one size, and a fresh 1080p float image a frame is 8 MB the kernel maps anew),
  // so the caller must be done with them.
  bool read(cv::Mat& colour, ImageF& gray) {
    if (ended_) return false;
    if (!pending_.valid()) start();
    pending_.get();  // rethrows what reading this frame threw
    if (!got_) {
      ended_ = true;
      return false;
    }
    std::swap(colour, colour_);
    std::swap(gray, gray_);
    start();
    return true;
  }

 private:
  void start() {
    pending_ = worker_.run([this] { got_ = source_->read(colour_, gray_); });
  }

  FrameSource* source_;
  cv::Mat colour_;
  ImageF gray_;
  bool got_ = false, ended_ = false;
  std::future<void> pending_;
  // Last: destroyed first, it finishes a read in flight before the members that read
  // writes go.
  Worker worker_;
};

}  // namespace facsimile::io
