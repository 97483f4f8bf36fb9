// An image as `flow A B`, `fit` and a folder of frames read it (io/image_io.h): any
// file OpenCV's decoders take, in grey floats and in colour.
#include <opencv2/imgcodecs.hpp>

#include "fuzz_input.h"
#include "io/image_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace facsimile;
  const std::string path = fuzz::scratchFile(data, size, ".img");
  fuzz::refusalsAllowed([&] { (void)io::loadGray(path); });
  fuzz::refusalsAllowed([&] { (void)io::readImage(path, cv::IMREAD_COLOR); });
  return 0;
}
