// Reading frames and images from disk into the engine's float layout, with errors
// that name the file and what was wrong with it.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <string_view>

#include "core/image.h"

namespace facsimile::io {

// The decoded image, as cv::imread(path, flags) gives it, after the checks of
// io/input_file.h; InputError naming the file when OpenCV cannot decode it.
cv::Mat readImage(const std::string& path, int flags);
// The same for an image's bytes (a texture inside a .glb), `name` standing for the
// file in the messages.
cv::Mat decodeImage(std::string_view bytes, const std::string& name, int flags);

// Any image OpenCV decodes (grey, colour, 8 or 16 bit, float), as grey 0..255 floats;
// images with NaN or infinite pixels are refused (InputError naming the file).
ImageF loadGray(const std::string& path);

// Writes an 8-bit image (1 or 3 channels, 0..255 floats, rounded and clamped) to any
// format OpenCV encodes by extension. Written to a temporary name and renamed, so a
// failed write never leaves a half-written file under the final name.
void saveImage(const std::string& path, const ImageF& image);

// Throws InputError unless OpenCV can encode an image under this file name's extension
// (checked before any work, so a bad --png name never leaves other outputs behind).
void checkImageWritable(const std::string& path);

}  // namespace facsimile::io
