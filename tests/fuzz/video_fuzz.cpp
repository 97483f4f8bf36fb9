// A video as `track` reads it (io/frame_source.h), up to its 30th frame: opened by
// FFmpeg, each frame checked against the first, a decode failure short of the
// container's count an error.
#include "fuzz_input.h"
#include "io/frame_source.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace facsimile;
  const std::string path = fuzz::scratchFile(data, size, ".vid");
  fuzz::refusalsAllowed([&] {
    io::FrameSource source(path);
    cv::Mat colour;
    ImageF gray;
    for (int i = 0; i < 30 && source.read(colour, gray); ++i) {
    }
  });
  return 0;
}
