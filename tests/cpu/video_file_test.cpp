// io/video_file.h's videos: H.264 in an .mp4 (io/h264_writer.h) where FFmpeg has
// libx264 — what browsers play (issue 21: every video was MPEG-4 Part 2) — with every
// frame written there when read back, an odd size padded to the even one 4:2:0 needs,
// and the pictures what was written, to the codec's loss.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <string>

#include "io/video_file.h"

namespace facsimile::io {
namespace {

namespace fs = std::filesystem;

struct Scratch {
  fs::path dir = fs::path(::testing::TempDir()) / ("video_file_test_" + std::to_string(::getpid()));
  Scratch() { fs::create_directories(dir); }
  ~Scratch() { fs::remove_all(dir); }
};

// A smooth picture that moves with `k`: enough texture for the codec to have work.
cv::Mat picture(cv::Size size, int k) {
  cv::Mat image(size, CV_8UC3);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      image.at<cv::Vec3b>(y, x) = {static_cast<uchar>((x * 2 + k * 3) % 256), static_cast<uchar>((y * 3) % 256),
                                   static_cast<uchar>(((x + y) * 2 + k) % 256)};
  cv::GaussianBlur(image, image, {5, 5}, 1.5);
  return image;
}

TEST(VideoFile, WritesH264WithEveryFrame) {
  Scratch scratch;
  for (const cv::Size size : {cv::Size(160, 120), cv::Size(101, 77)}) {
    SCOPED_TRACE(std::to_string(size.width) + "x" + std::to_string(size.height));
    constexpr int kFrames = 12;
    const std::string stem = (scratch.dir / ("v" + std::to_string(size.width))).string();
    VideoFile video(stem, 25.0, size);
    EXPECT_EQ(video.codec(), "h264");
    EXPECT_EQ(video.path(), stem + ".mp4");
    for (int k = 0; k < kFrames; ++k) video.write(picture(size, k));
    ASSERT_NO_THROW(video.close());

    cv::VideoCapture capture(video.path(), cv::CAP_FFMPEG);
    ASSERT_TRUE(capture.isOpened());
    const int fourcc = static_cast<int>(capture.get(cv::CAP_PROP_FOURCC));
    const std::string tag{static_cast<char>(fourcc & 255), static_cast<char>((fourcc >> 8) & 255),
                          static_cast<char>((fourcc >> 16) & 255), static_cast<char>((fourcc >> 24) & 255)};
    EXPECT_TRUE(tag == "avc1" || tag == "h264" || tag == "H264") << tag;
    int frames = 0;
    for (cv::Mat frame; capture.read(frame); ++frames) {
      // Padded to even sides by its last row and column.
      ASSERT_EQ(frame.cols, size.width + (size.width & 1));
      ASSERT_EQ(frame.rows, size.height + (size.height & 1));
      const cv::Mat written = picture(size, frames);
      EXPECT_LT(cv::norm(frame(cv::Rect({0, 0}, size)), written, cv::NORM_L1) / written.total() / 3.0, 6.0)
          << "frame " << frames;
    }
    EXPECT_EQ(frames, kFrames);
  }
}

}  // namespace
}  // namespace facsimile::io
