#include "support/test_images.h"

#include <filesystem>
#include <opencv2/videoio.hpp>
#include <stdexcept>

#include "io/image_io.h"
#include "io/mat_convert.h"

namespace facsimile::testing {

namespace {
std::string dataPath(const std::string& name) {
  const std::string path = std::string(FACSIMILE_TEST_IMAGES) + "/" + name;
  if (!std::filesystem::exists(path))
    throw std::runtime_error("test image " + path + " is missing: install opencv-doc (scripts/setup.sh does)");
  return path;
}
}  // namespace

ImageF opencvImage(const std::string& name) { return io::loadGray(dataPath(name)); }

ImageF megamindFrame(int index) {
  cv::VideoCapture video(dataPath("Megamind.avi"));
  if (!video.isOpened()) throw std::runtime_error("cannot open Megamind.avi");
  video.set(cv::CAP_PROP_POS_FRAMES, index);
  cv::Mat frame;
  if (!video.read(frame) || frame.empty()) throw std::runtime_error("cannot read Megamind.avi frame " + std::to_string(index));
  return io::toGrayF(frame);
}

ImageF megamindFace(int index) { return crop(megamindFrame(index), 140, 60, 440, 330); }

ImageF crop(const ImageF& image, int x, int y, int width, int height) {
  if (x < 0 || y < 0 || x + width > image.width || y + height > image.height)
    throw std::runtime_error("crop outside the image");
  ImageF out(width, height, image.channels);
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i)
      for (int c = 0; c < image.channels; ++c) out.at(i, j, c) = image.at(x + i, y + j, c);
  return out;
}

}  // namespace facsimile::testing
