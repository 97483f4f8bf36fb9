// Opening a file a user named, with the errors every reader gives alike: one line
// naming the file and saying whether it is missing, a folder, or unreadable.
#pragma once

#include <fstream>
#include <string>
#include <string_view>

namespace facsimile::io {

// The file opened for binary reading. InputError "'PATH': no such file", "'PATH': is
// a directory, not KIND" (KIND e.g. "an image", "a .pts file") or "'PATH': cannot be
// opened for reading".
std::ifstream openInputFile(const std::string& path, std::string_view kind);

// The whole file, after the same checks.
std::string readInputFile(const std::string& path, std::string_view kind);

// OpenCV's message as one line (its messages end in newlines and spaces).
std::string trimmedMessage(std::string text);

}  // namespace facsimile::io
