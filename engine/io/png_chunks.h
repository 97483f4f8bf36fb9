// A PNG's chunk structure (PNG 1.2 §5.3: big-endian length, type, data, CRC-32 of the
// type and data), walked before the file reaches OpenCV: libpng reports a cut-short or
// damaged file by printing "libpng error: ..." to stderr itself, a second line beside
// ours that a command-line tool cannot take back.
#pragma once

#include <string>
#include <string_view>

namespace facsimile::io {

// For a PNG: InputError "'<name>': the PNG is cut short (...)" or "... is damaged (...)"
// unless its chunks, each with a correct CRC, run from the signature to IEND. The image
// data inside them is libpng's to decode.
void checkPngChunks(std::string_view bytes, const std::string& name);

}  // namespace facsimile::io
