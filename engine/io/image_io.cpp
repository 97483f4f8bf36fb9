#include "io/image_io.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <span>
#include <system_error>
#include <vector>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/input_file.h"
#include "io/mat_convert.h"
#include "io/png_chunks.h"

namespace facsimile::io {

namespace {
bool allFinite(const ImageF& image) {
  return std::all_of(image.data.begin(), image.data.end(), [](float value) { return std::isfinite(value); });
}
}  // namespace

cv::Mat readImage(const std::string& path, int flags) {
  // Read here, not by imread, which says only "empty" for a missing file, a folder
  // and an unreadable one alike.
  return decodeImage(readInputFile(path, "an image"), path, flags);
}

cv::Mat decodeImage(std::string_view bytes, const std::string& name, int flags) {
  if (bytes.empty()) throw InputError("'" + name + "': is empty, not an image");
  if (bytes.size() > static_cast<size_t>(std::numeric_limits<int>::max()))
    throw InputError("'" + name + "': over 2 GB, more than OpenCV decodes");
  checkPngChunks(bytes, name);
  cv::Mat mat;
  try {
    // imdecode only reads the bytes; its Mat header cannot say so.
    mat = cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data())), flags);
  } catch (const cv::Exception& e) {
    throw InputError("'" + name + "': OpenCV could not decode it (" + trimmedMessage(e.msg) + ")");
  }
  if (mat.empty()) throw InputError("'" + name + "': not an image OpenCV can decode");
  return mat;
}

ImageF loadGray(const std::string& path) {
  const cv::Mat mat = readImage(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
  ImageF gray;
  try {
    // Float formats (TIFF, PFM, EXR) can hold NaN and infinities, which no stage of
    // the flow is defined for (a NaN pixel crashed the CPU backend).
    if (!cv::checkRange(mat)) throw InputError("has NaN or infinite pixels");
    gray = toGrayF(mat);
  } catch (const InputError& e) {
    throw InputError("'" + path + "': " + e.what());
  } catch (const cv::Exception& e) {
    throw InputError("'" + path + "': OpenCV could not convert it to grey (" + trimmedMessage(e.msg) + ")");
  }
  // A finite double can still be too large for a float.
  if (!allFinite(gray)) throw InputError("'" + path + "': has pixel values beyond the range of 32-bit floats");
  return gray;
}

void checkImageWritable(const std::string& path) {
  bool ok = false;
  try {
    ok = cv::haveImageWriter(path);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw InputError("'" + path + "': no image encoder for this extension (use .png, .jpg, .bmp, ...)");
}

void saveImage(const std::string& path, const ImageF& image) {
  const cv::Mat mat = toMat8(image);
  // Encode under the final name's extension, then write the bytes ourselves.
  std::vector<uchar> bytes;
  bool encoded = false;
  try {
    encoded = cv::imencode(std::filesystem::path(path).extension().string(), mat, bytes);
  } catch (const cv::Exception& e) {
    throw InputError("'" + path + "': cannot encode an image with this extension (" + trimmedMessage(e.msg) + ")");
  }
  if (!encoded) throw InputError("'" + path + "': OpenCV could not encode the image");
  writeFileAtomically(path, std::span(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace facsimile::io
