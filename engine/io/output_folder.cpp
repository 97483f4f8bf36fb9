#include "io/output_folder.h"

#include <unistd.h>

#include <filesystem>

#include "core/error.h"

namespace facsimile::io {

namespace fs = std::filesystem;

void checkOutputFolder(const std::string& folder, const std::string& option) {
  const std::string name = option + " '" + folder + "'";
  if (folder.empty()) throw InputError(option + ": expected a folder name");
  std::error_code ec;
  fs::path at = fs::absolute(folder, ec);
  if (ec) throw InputError(name + ": not a usable path");
  // The folder itself if it exists, else the nearest existing folder above it, must
  // be a writable folder.
  while (!fs::exists(at, ec)) {
    if (!at.has_parent_path() || at.parent_path() == at) throw InputError(name + ": no existing folder above it");
    at = at.parent_path();
  }
  if (!fs::is_directory(at, ec))
    throw InputError(name + ": cannot be made, '" + at.string() + "' is a file, not a folder");
  if (::access(at.c_str(), W_OK | X_OK) != 0)
    throw InputError(name + ": cannot be written ('" + at.string() + "' is not writable)");
}

}  // namespace facsimile::io
