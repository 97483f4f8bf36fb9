// FrameReadAhead gives what FrameSource gives, frame for frame, and a frame that
// cannot be read fails the read() that asks for it, after every frame before it.
#include "io/frame_read_ahead.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "core/error.h"

namespace facsimile::io {
namespace {

namespace fs = std::filesystem;

// A folder of `count` 24×16 images, each a different grey; `broken` (1-based, 0 for
// none) is a file that is no image.
fs::path writeFrames(const std::string& name, int count, int broken) {
  const fs::path folder = fs::temp_directory_path() / ("facsimile_read_ahead_" + name);
  fs::remove_all(folder);
  fs::create_directories(folder);
  for (int i = 1; i <= count; ++i) {
    char file[32];
    std::snprintf(file, sizeof file, "%04d.png", i);
    if (i == broken) {
      std::ofstream(folder / file) << "not an image";
    } else {
      cv::imwrite((folder / file).string(), cv::Mat(16, 24, CV_8UC3, cv::Scalar(10 * i, 20 * i, 5 * i)));
    }
  }
  return folder;
}

TEST(FrameReadAhead, GivesTheSourcesFramesInOrder) {
  const fs::path folder = writeFrames("clean", 6, 0);
  FrameSource direct(folder.string()), ahead(folder.string());
  FrameReadAhead reader(ahead);
  cv::Mat a, b;
  ImageF ga, gb;
  for (int i = 1; i <= 6; ++i) {
    ASSERT_TRUE(direct.read(a, ga));
    ASSERT_TRUE(reader.read(b, gb)) << "frame " << i;
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0) << "frame " << i;
    EXPECT_EQ(ga.data, gb.data) << "frame " << i;
  }
  EXPECT_FALSE(reader.read(b, gb));
  EXPECT_FALSE(reader.read(b, gb));  // and stays at the end
  fs::remove_all(folder);
}

TEST(FrameReadAhead, AFrameThatCannotBeReadFailsItsOwnRead) {
  const fs::path folder = writeFrames("broken", 5, 4);
  FrameSource source(folder.string());
  FrameReadAhead reader(source);
  cv::Mat colour;
  ImageF gray;
  for (int i = 1; i <= 3; ++i) ASSERT_TRUE(reader.read(colour, gray)) << "frame " << i;
  try {
    reader.read(colour, gray);
    FAIL() << "frame 4 is no image";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("0004.png"), std::string::npos) << e.what();
  }
  fs::remove_all(folder);
}

// A frame handed over is the caller's: reading on does not write into it.
TEST(FrameReadAhead, HandedOverFramesAreNotWrittenAgain) {
  const fs::path folder = writeFrames("kept", 3, 0);
  FrameSource source(folder.string());
  FrameReadAhead reader(source);
  cv::Mat first, later;
  ImageF gray;
  ASSERT_TRUE(reader.read(first, gray));
  const cv::Mat kept = first;  // shares first's pixels
  const cv::Mat copy = first.clone();
  ASSERT_TRUE(reader.read(later, gray));
  ASSERT_TRUE(reader.read(later, gray));
  EXPECT_EQ(cv::norm(kept, copy, cv::NORM_INF), 0.0);
  fs::remove_all(folder);
}

}  // namespace
}  // namespace facsimile::io
