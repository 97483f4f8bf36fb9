// Reading and writing optical flow as Middlebury `.flo` files (Baker et al. 2011), the
// format ground truth and other implementations (OpenCV's cv::writeOpticalFlow) use:
//
//   float32 202021.25 (the bytes "PIEH"), int32 width, int32 height,
//   then width*height (u, v) float32 pairs, row-major; all little-endian.
#pragma once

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

}  // namespace facsimile::flow
