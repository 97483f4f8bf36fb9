// What every fuzz target shares: the one refusal a parser may give (InputError, which
// the CLI prints as its one line), and a scratch file for the readers that open a
// path (OpenCV's image and video readers).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/error.h"

namespace facsimile::fuzz {

// The input as text or bytes.
inline std::string asString(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Writes the input to this process's scratch file (ending in `extension`) and returns
// its path; the file is replaced on every call and removed at exit.
std::string scratchFile(const uint8_t* data, size_t size, std::string_view extension);

// Runs `parse`; an InputError is a refusal and fine, anything else escapes to the
// fuzzer as a finding (an uncaught exception aborts).
template <typename Parse>
void refusalsAllowed(Parse&& parse) {
  try {
    parse();
  } catch (const InputError&) {
  }
}

}  // namespace facsimile::fuzz
