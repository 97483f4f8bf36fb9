#include "io/color_image.h"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <span>
#include <system_error>
#include <vector>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "io/input_file.h"

namespace facsimile::io {

namespace {

std::vector<uchar> encode(const std::string& extension, const ImageRGBA& image, const std::string& what) {
  if (image.empty() || image.data.size() != image.pixels() * 4)
    throw Error(what + ": the image is empty or its size does not match its pixels");
  std::vector<uchar> bytes;
  bool encoded = false;
  try {
    encoded = cv::imencode(extension, toBgra(image), bytes);
  } catch (const cv::Exception& e) {
    throw InputError(what + ": cannot encode an image with this extension (" + trimmedMessage(e.msg) + ")");
  }
  if (!encoded) throw InputError(what + ": OpenCV could not encode the image");
  return bytes;
}

}  // namespace

ImageRGBA fromMat(const cv::Mat& decoded) {
  cv::Mat eight;
  if (decoded.depth() == CV_8U) eight = decoded;
  else if (decoded.depth() == CV_16U) decoded.convertTo(eight, CV_8U, 1.0 / 257.0);
  else if (decoded.depth() == CV_32F || decoded.depth() == CV_64F) decoded.convertTo(eight, CV_8U, 255.0);
  else decoded.convertTo(eight, CV_8U);
  cv::Mat rgba;
  switch (eight.channels()) {
    case 1: cv::cvtColor(eight, rgba, cv::COLOR_GRAY2RGBA); break;
    case 3: cv::cvtColor(eight, rgba, cv::COLOR_BGR2RGBA); break;
    case 4: cv::cvtColor(eight, rgba, cv::COLOR_BGRA2RGBA); break;
    default: throw InputError("has " + std::to_string(eight.channels()) + " channels (expected 1, 3 or 4)");
  }
  ImageRGBA image(rgba.cols, rgba.rows);
  for (int y = 0; y < rgba.rows; ++y) std::memcpy(image.at(0, y), rgba.ptr(y), static_cast<size_t>(rgba.cols) * 4);
  return image;
}

cv::Mat toBgra(const ImageRGBA& image) {
  const cv::Mat rgba(image.height, image.width, CV_8UC4, const_cast<uint8_t*>(image.data.data()));
  cv::Mat bgra;
  cv::cvtColor(rgba, bgra, cv::COLOR_RGBA2BGRA);
  return bgra;
}


ImageRGBA loadColor(const std::string& path) { return decodeColor(readInputFile(path, "an image"), path); }

ImageRGBA decodeColor(std::string_view bytes, const std::string& name) {
  const cv::Mat mat = decodeImage(bytes, name, cv::IMREAD_UNCHANGED);
  try {
    if (!cv::checkRange(mat)) throw InputError("has NaN or infinite pixels");
    return fromMat(mat);
  } catch (const InputError& e) {
    throw InputError("'" + name + "': " + e.what());
  } catch (const cv::Exception& e) {
    throw InputError("'" + name + "': OpenCV could not convert it to colour (" + trimmedMessage(e.msg) + ")");
  }
}

void saveColor(const std::string& path, const ImageRGBA& image) {
  const std::vector<uchar> bytes = encode(std::filesystem::path(path).extension().string(), image, "'" + path + "'");
  writeFileAtomically(path, std::span(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

std::string encodePng(const ImageRGBA& image) {
  const std::vector<uchar> bytes = encode(".png", image, "encoding a PNG");
  return std::string(bytes.begin(), bytes.end());
}

}  // namespace facsimile::io
