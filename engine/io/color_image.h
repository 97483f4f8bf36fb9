// Colour pictures on disk as the engine's ImageRGBA: the photo a face is fitted to,
// the textures the face carries, rendered frames. Errors name the file and the fault.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <string_view>

#include "core/image_rgba.h"

namespace facsimile::io {

// Any image OpenCV decodes (grey, colour, with or without alpha, 8 or 16 bit), as
// 8-bit RGBA (alpha 255 where the file has none). InputError "'<path>': ..." for a
// missing file, a folder, an unreadable file or one that is not a decodable image.
ImageRGBA loadColor(const std::string& path);
// The same for an image's bytes (a texture inside a .glb), `name` standing for the
// file in the messages.
ImageRGBA decodeColor(std::string_view bytes, const std::string& name);

// Writes `image` in the format its extension names (.png keeps the alpha), through
// the atomic writer: a failed write leaves no file and whatever was there untouched.
void saveColor(const std::string& path, const ImageRGBA& image);

// 8-bit RGBA from any Mat OpenCV decodes or draws (1, 3 or 4 channels in its BGR(A)
// order; 16-bit scaled by 1/257, float taken as 0..1). InputError for other counts.
ImageRGBA fromMat(const cv::Mat& mat);
// The image as a BGRA Mat (OpenCV's channel order), sharing no memory.
cv::Mat toBgra(const ImageRGBA& image);

// The encoded bytes of `image` as a PNG (what glTF embeds); Error if OpenCV cannot.
std::string encodePng(const ImageRGBA& image);

}  // namespace facsimile::io
