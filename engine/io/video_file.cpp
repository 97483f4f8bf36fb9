#include "io/video_file.h"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "io/h264_writer.h"

namespace facsimile::io {

VideoFile::VideoFile(const std::string& stem, double fps, cv::Size size) : size_(size) {
  std::error_code ec;
  path_ = stem + ".mp4";
  h264_ = H264Writer::open(path_, fps, size);
  if (h264_) {
    codec_ = "h264";
    return;
  }
  std::filesystem::remove(path_, ec);
  if (writer_.open(path_, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps, size)) {
    codec_ = "mpeg4";
    return;
  }
  std::filesystem::remove(path_, ec);
  codec_ = "mjpeg";
  path_ = stem + ".avi";
  if (!writer_.open(path_, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, size))
    throw InputError("'" + path_ + "': OpenCV can write neither an mp4 nor an avi video here");
}

VideoFile::~VideoFile() {
  stopEncoder();
  if (!closed_) writer_.release();
}

void VideoFile::write(const cv::Mat& frame) {
  if (frame.size() != size_ || frame.type() != CV_8UC3)
    throw Error("'" + path_ + "': a frame of another size or type than the video's");
  writeDrawn([&](cv::Mat& buffer) { frame.copyTo(buffer); });
}

void VideoFile::writeDrawn(const std::function<void(cv::Mat&)>& draw) {
  if (closed_) throw Error("'" + path_ + "': written after close()");
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return queued_.size() < kQueued || failure_; });
  rethrowFailure();
  cv::Mat buffer;
  if (!spare_.empty()) {
    buffer = std::move(spare_.back());
    spare_.pop_back();
  }
  // Drawn outside the lock: the encoder thread goes on meanwhile.
  lock.unlock();
  draw(buffer);
  if (buffer.size() != size_ || buffer.type() != CV_8UC3)
    throw Error("'" + path_ + "': a frame drawn at another size or type than the video's");
  lock.lock();
  queued_.push_back(std::move(buffer));
  ++frames_;
  if (!encoder_.joinable()) encoder_ = std::thread([this] { encodeQueued(); });
  lock.unlock();
  changed_.notify_all();
}

void VideoFile::encodeQueued() {
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return !queued_.empty() || ending_; });
    if (queued_.empty()) return;  // ending, nothing left
    cv::Mat frame = std::move(queued_.front());
    queued_.pop_front();
    lock.unlock();
    std::exception_ptr failure;
    try {
      if (!failure_) {  // failure_ is only set here, on this thread
        if (h264_) h264_->write(frame);
        else writer_.write(frame);
      }
    } catch (...) {
      failure = std::current_exception();
    }
    lock.lock();
    if (failure) failure_ = failure;
    spare_.push_back(std::move(frame));
    changed_.notify_all();
  }
}

void VideoFile::stopEncoder() {
  {
    std::lock_guard lock(mutex_);
    ending_ = true;
  }
  changed_.notify_all();
  if (encoder_.joinable()) encoder_.join();
}

void VideoFile::rethrowFailure(const std::string& after) {
  if (!failure_) return;
  try {
    std::rethrow_exception(failure_);
  } catch (const std::exception& e) {
    throw InputError("'" + path_ + "': could not be written (" + withoutSubject(e.what(), path_) + ")" + after);
  }
}

namespace {

// Whether the file's top-level structure is whole: an MP4's boxes (ISO/IEC 14496-12
// §4.2: 32-bit big-endian size, then the type; size 1 = a 64-bit size follows)
// cover the file exactly and include the index ('moov', written on release); an
// AVI's RIFF chunk (little-endian size after "RIFF") covers it. Checked before any
// decoder opens the file, so that a broken one is refused quietly (FFmpeg and
// GStreamer print their own complaints on stderr otherwise).
bool wholeContainer(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  in.seekg(0, std::ios::end);
  const std::uint64_t size = static_cast<std::uint64_t>(in.tellg());
  in.seekg(0);
  unsigned char head[16];
  if (size < 12 || !in.read(reinterpret_cast<char*>(head), 12)) return false;
  if (std::memcmp(head, "RIFF", 4) == 0) {
    const std::uint64_t riff = head[4] | head[5] << 8 | head[6] << 16 | std::uint64_t(head[7]) << 24;
    return riff + 8 == size;
  }
  bool index = false;
  for (std::uint64_t at = 0; at < size;) {
    in.seekg(static_cast<std::streamoff>(at));
    if (size - at < 8 || !in.read(reinterpret_cast<char*>(head), 8)) return false;
    std::uint64_t box = std::uint64_t(head[0]) << 24 | head[1] << 16 | head[2] << 8 | head[3];
    if (box == 1) {
      if (size - at < 16 || !in.read(reinterpret_cast<char*>(head + 8), 8)) return false;
      box = 0;
      for (int i = 8; i < 16; ++i) box = box << 8 | head[i];
    } else if (box == 0) {
      box = size - at;  // "to the end of the file"
    }
    if (box < 8 || box > size - at) return false;
    index = index || std::memcmp(head + 4, "moov", 4) == 0;
    at += box;
  }
  return index;
}

}  // namespace

void VideoFile::close() {
  if (closed_) return;
  closed_ = true;
  stopEncoder();
  {
    std::lock_guard lock(mutex_);
    if (h264_ && !failure_) {
      try {
        h264_->close();
      } catch (...) {
        failure_ = std::current_exception();
      }
    }
    if (!h264_) writer_.release();
  }
  // Whole, then the container's own frame count (no decoding): a cut-short file
  // or one whose index never reached the disk is reported here. A file that is not
  // whole plays nowhere; it is removed rather than left under the video's name.
  const bool whole = wholeContainer(path_);
  if (!whole) {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  const std::string removed = whole ? "" : ", and was removed";
  rethrowFailure(removed);
  int read = -1;
  if (whole) {
    cv::VideoCapture check(path_, cv::CAP_ANY);  // whichever backend wrote it (FFmpeg, or OpenCV's own MJPEG)
    if (check.isOpened()) read = static_cast<int>(check.get(cv::CAP_PROP_FRAME_COUNT));
  }
  if (read != frames_)
    throw InputError("'" + path_ + "': could not be written (" + std::to_string(frames_) + " frames written, " +
                     (read < 0 ? std::string("the file is not whole") : std::to_string(read) + " read back") +
                     "; is the disk full?)" + removed);
}

}  // namespace facsimile::io
