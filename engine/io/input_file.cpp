#include "io/input_file.h"

#include <filesystem>
#include <sstream>
#include <system_error>

#include "core/error.h"

namespace facsimile::io {

std::ifstream openInputFile(const std::string& path, std::string_view kind) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) throw InputError("'" + path + "': no such file");
  if (std::filesystem::is_directory(status))
    throw InputError("'" + path + "': is a directory, not " + std::string(kind));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("'" + path + "': cannot be opened for reading");
  return in;
}

std::string readInputFile(const std::string& path, std::string_view kind) {
  std::ifstream in = openInputFile(path, kind);
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError("'" + path + "': could not be read");
  return text.str();
}

std::string trimmedMessage(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

}  // namespace facsimile::io
