#include "io/png_chunks.h"

#include <zlib.h>

#include <cstdint>

#include "core/error.h"

namespace facsimile::io {

namespace {

constexpr std::string_view kSignature("\x89PNG\r\n\x1a\n", 8);

uint32_t bigEndian(std::string_view bytes, size_t at) {
  uint32_t word = 0;
  for (size_t i = 0; i < 4; ++i) word = (word << 8) | static_cast<unsigned char>(bytes[at + i]);
  return word;
}

bool isPng(std::string_view bytes) { return bytes.substr(0, kSignature.size()) == kSignature; }

}  // namespace

void checkPngChunks(std::string_view bytes, const std::string& name) {
  if (!isPng(bytes)) return;
  const auto cut = [&](const std::string& what) { throw InputError("'" + name + "': the PNG is cut short (" + what + ")"); };
  size_t at = kSignature.size();
  for (;;) {
    if (bytes.size() - at < 12) cut(at == bytes.size() ? "no IEND chunk" : "a chunk header at byte " + std::to_string(at));
    const uint32_t length = bigEndian(bytes, at);
    const std::string type(bytes.substr(at + 4, 4));
    if (length > bytes.size() - at - 12)
      cut("chunk '" + type + "' at byte " + std::to_string(at) + " runs past the end of the file");
    const auto* typeAndData = reinterpret_cast<const Bytef*>(bytes.data() + at + 4);
    const uLong crc = crc32(crc32(0L, Z_NULL, 0), typeAndData, length + 4);
    if (crc != bigEndian(bytes, at + 8 + length))
      throw InputError("'" + name + "': the PNG is damaged (chunk '" + type + "' at byte " + std::to_string(at) +
                       " fails its CRC)");
    at += 12 + length;
    if (type == "IEND") return;
  }
}

}  // namespace facsimile::io
