// facsimile::Error — the one exception type the engine throws.
//
// Every failure that reaches a user names what was being done and with which input
// ("reading 'a.png': not an image OpenCV can decode"). The CLI catches it, prints
// what() on one line and exits non-zero; the engine itself never exits or aborts.
#pragma once

#include <stdexcept>
#include <string>

namespace facsimile {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// Bad input from a user (a file, an argument, a size): distinguishes "you asked for
// something impossible" from internal or driver failures, which stay plain Error.
class InputError : public Error {
 public:
  explicit InputError(const std::string& message) : Error(message) {}
};

// A message about `subject` without its leading "'subject': ", for a message that
// names the subject itself: "'out/a.mp4': H.264 writing failed (...)" → "H.264
// writing failed (...)". Any other message is returned whole.
inline std::string withoutSubject(const std::string& message, const std::string& subject) {
  const std::string prefix = "'" + subject + "': ";
  return message.rfind(prefix, 0) == 0 ? message.substr(prefix.size()) : message;
}

}  // namespace facsimile
