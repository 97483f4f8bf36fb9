#include "io/image_io.h"

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <system_error>

#include "core/error.h"
#include "io/mat_convert.h"

namespace facsimile::io {

namespace {
std::string trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}
}  // namespace

ImageF loadGray(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError("'" + path + "': no such file");
  if (std::filesystem::is_directory(path, ec)) throw InputError("'" + path + "': is a directory, not an image");
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw InputError("'" + path + "': cannot be opened for reading");
  }
  cv::Mat mat;
  try {
    mat = cv::imread(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
  } catch (const cv::Exception& e) {
    throw InputError("'" + path + "': OpenCV could not decode it (" + trimmed(e.msg) + ")");
  }
  if (mat.empty()) throw InputError("'" + path + "': not an image OpenCV can decode");
  return toGrayF(mat);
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
  const std::filesystem::path final(path);
  const std::filesystem::path temp = final.parent_path() / (".tmp-" + final.filename().string());
  bool ok = false;
  try {
    // Encode under the final name's extension, then write the bytes ourselves.
    std::vector<uchar> bytes;
    ok = cv::imencode(final.extension().string(), mat, bytes);
    if (ok) {
      std::ofstream out(temp, std::ios::binary);
      out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
      out.close();
      ok = static_cast<bool>(out);
    }
  } catch (const cv::Exception& e) {
    throw InputError("'" + path + "': cannot encode an image with this extension (" + trimmed(e.msg) + ")");
  }
  std::error_code ec;
  if (!ok) {
    std::filesystem::remove(temp, ec);
    throw InputError("'" + path + "': could not be written");
  }
  std::filesystem::rename(temp, final, ec);
  if (ec) {
    std::filesystem::remove(temp, ec);
    throw InputError("'" + path + "': could not be written (" + ec.message() + ")");
  }
}

}  // namespace facsimile::io
