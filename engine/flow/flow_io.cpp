#include "flow/flow_io.h"

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "core/error.h"
#include "io/atomic_file.h"

namespace facsimile::flow {

namespace {

// The magic is the float 202021.25, whose little-endian bytes spell "PIEH"; comparing
// the bytes avoids depending on how the host reads floats.
constexpr char kMagic[4] = {'P', 'I', 'E', 'H'};
constexpr std::uint64_t kHeaderBytes = 12;
// Far beyond any real flow field, small enough that a corrupt header can never make
// us allocate more than 2 GiB (and only when the file really is that large).
constexpr int kMaxSide = 32768;
constexpr std::uint64_t kMaxPixels = std::uint64_t{1} << 28;

std::string named(const std::string& path) { return "'" + path + "'"; }

void putWord(char* out, std::uint32_t word) {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<char>((word >> (8 * i)) & 0xffu);
}

std::uint32_t getWord(const char* in) {
  std::uint32_t word = 0;
  for (int i = 0; i < 4; ++i) word |= std::uint32_t{static_cast<unsigned char>(in[i])} << (8 * i);
  return word;
}

// .flo is little-endian whatever the host; on a big-endian one each float's bytes
// are reversed (as bytes, so every bit pattern survives, NaN payloads included).
void swapWordsIfBigEndian(char* words, std::size_t count) {
  if constexpr (std::endian::native == std::endian::big) {
    for (char* word = words; word != words + 4 * count; word += 4) {
      std::swap(word[0], word[3]);
      std::swap(word[1], word[2]);
    }
  }
}

bool plausibleSize(std::int64_t width, std::int64_t height) {
  return width <= kMaxSide && height <= kMaxSide && static_cast<std::uint64_t>(width * height) <= kMaxPixels;
}

}  // namespace

void writeFlo(const std::string& path, const ImageF& flow) {
  if (flow.channels != 2)
    throw InputError(named(path) + ": a .flo file holds 2-channel flow, got " + std::to_string(flow.channels) +
                     " channels");
  if (flow.width <= 0 || flow.height <= 0 || flow.data.size() != flow.pixels() * 2)
    throw InputError(named(path) + ": cannot write an empty or malformed flow field");
  // Refuse what readFlo would refuse, so every file we write can be read back.
  if (!plausibleSize(flow.width, flow.height))
    throw InputError(named(path) + ": flow field " + std::to_string(flow.width) + "x" +
                     std::to_string(flow.height) + " is larger than a .flo file may be");

  std::vector<char> bytes(kHeaderBytes + flow.bytes());
  std::memcpy(bytes.data(), kMagic, 4);
  putWord(bytes.data() + 4, static_cast<std::uint32_t>(flow.width));
  putWord(bytes.data() + 8, static_cast<std::uint32_t>(flow.height));
  std::memcpy(bytes.data() + kHeaderBytes, flow.data.data(), flow.bytes());
  swapWordsIfBigEndian(bytes.data() + kHeaderBytes, flow.data.size());
  io::writeFileAtomically(path, bytes);
}

ImageF readFlo(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) throw InputError(named(path) + ": no such file");
  if (fs::is_directory(status)) throw InputError(named(path) + ": is a directory, not a .flo file");

  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(named(path) + ": cannot be opened for reading");
  // The size of the stream we are about to read, not of whatever the name points
  // to by then.
  in.seekg(0, std::ios::end);
  const std::streamoff end = in.tellg();
  in.seekg(0, std::ios::beg);
  if (end < 0 || !in) throw InputError(named(path) + ": cannot determine its size (not a regular file?)");
  return readFlo(in, static_cast<std::uint64_t>(end), path);
}

ImageF readFlo(std::istream& in, std::uint64_t fileBytes, const std::string& name) {
  char header[kHeaderBytes] = {};
  in.read(header, static_cast<std::streamsize>(std::min(fileBytes, kHeaderBytes)));
  if (fileBytes >= 4 && std::memcmp(header, kMagic, 4) != 0)
    throw InputError(named(name) + ": not a .flo file (bad magic)");
  if (fileBytes < kHeaderBytes)
    throw InputError(named(name) + ": truncated .flo header (" + std::to_string(fileBytes) + " bytes, need " +
                     std::to_string(kHeaderBytes) + ")");

  const std::int64_t width = static_cast<std::int32_t>(getWord(header + 4));
  const std::int64_t height = static_cast<std::int32_t>(getWord(header + 8));
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  if (width <= 0 || height <= 0)
    throw InputError(named(name) + ": invalid .flo size " + size + " (width and height must be positive)");
  if (!plausibleSize(width, height))
    throw InputError(named(name) + ": implausible .flo size " + size + " (at most " + std::to_string(kMaxSide) +
                     " per side and 2^28 pixels)");

  const std::uint64_t expected = kHeaderBytes + static_cast<std::uint64_t>(width * height) * 2 * sizeof(float);
  if (fileBytes < expected)
    throw InputError(named(name) + ": truncated: a " + size + " field needs " + std::to_string(expected) +
                     " bytes, the file has " + std::to_string(fileBytes));
  if (fileBytes > expected)
    throw InputError(named(name) + ": " + std::to_string(fileBytes - expected) + " bytes of trailing data after a " +
                     size + " field");

  ImageF flow(static_cast<int>(width), static_cast<int>(height), 2);
  in.read(reinterpret_cast<char*>(flow.data.data()), static_cast<std::streamsize>(flow.bytes()));
  // A file can still shrink between the size check and here.
  if (static_cast<std::uint64_t>(in.gcount()) != flow.bytes())
    throw InputError(named(name) + ": truncated while reading");
  swapWordsIfBigEndian(reinterpret_cast<char*>(flow.data.data()), flow.data.size());
  return flow;
}

}  // namespace facsimile::flow
