// Reading and writing optical flow as Middlebury `.flo` files (Baker et al. 2011), the
// format ground truth and other implementations (OpenCV's cv::writeOpticalFlow) use:
//
//   float32 202021.25 (the bytes "PIEH"), int32 width, int32 height,
//   then width*height (u, v) float32 pairs, row-major; all little-endian.
//
// OpenCV has cv::readOpticalFlow and cv::writeOpticalFlow (tests/cpu/flow_io_test.cpp
// checks that each reads the other's files bit-exactly); these are ours because the
// CLI reads files users name: OpenCV's reader returns an empty matrix for every fault
// without saying which, and allocates whatever size the header claims before reading
// a byte of it (a 12-byte file can ask for 16 GiB); its writer writes in place, so a
// full disk leaves half a file under the final name.
#pragma once

#include <cstdint>
#include <istream>
#include <string>

#include "core/image.h"

namespace facsimile::flow {

// Writes a 2-channel flow field. The bytes go to a temporary file in the same
// directory, renamed over `path` only once complete, so a failed write never leaves
// a half-written file under the final name. Throws InputError naming `path`.
void writeFlo(const std::string& path, const ImageF& flow);

// Reads a `.flo` file into a 2-channel ImageF, bit-exactly. The header is checked
// against the file's size before anything is allocated, so a corrupt or hostile
// header cannot ask for gigabytes; every problem is an InputError naming `path`.
ImageF readFlo(const std::string& path);

// The same from a stream holding `bytes` bytes from its read position (the file's
// size, or a buffer's); `name` is what errors call it.
ImageF readFlo(std::istream& in, std::uint64_t bytes, const std::string& name);

}  // namespace facsimile::flow
