#include "fuzz_input.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

#include "io/library_logs.h"

namespace facsimile::fuzz {

namespace {
std::string scratchPath;
void removeScratch() {
  if (!scratchPath.empty()) std::remove(scratchPath.c_str());
}
}  // namespace

std::string scratchFile(const uint8_t* data, size_t size, std::string_view extension) {
  if (scratchPath.empty()) {
    // One per process: libFuzzer's -fork and -jobs run several side by side.
    scratchPath = (std::filesystem::temp_directory_path() /
                   ("facsimile_fuzz_" + std::to_string(::getpid()) + std::string(extension)))
                      .string();
    std::atexit(removeScratch);
  }
  std::ofstream out(scratchPath, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) throw std::runtime_error("cannot write the scratch file " + scratchPath);
  return scratchPath;
}

}  // namespace facsimile::fuzz

// Every target as the CLI runs: OpenCV's and FFmpeg's own logging off (a texture in
// a .glb and an image both go through OpenCV's decoders, a video through FFmpeg).
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  facsimile::io::quietVideoLibraries();
  return 0;
}
