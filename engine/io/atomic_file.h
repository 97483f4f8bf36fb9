// Writing a whole file so that readers of its name only ever see the old contents or
// the complete new ones, never a half-written file: every engine output goes through here.
#pragma once

#include <span>
#include <string>

namespace facsimile::io {

// Writes `bytes` to a temporary file in `path`'s folder, named `.<name>.tmp-<pid>-<n>`
// (unique per process and call, created exclusively, so concurrent writers and a
// user's own files never meet), then renames it over `path`. No fsync: this guards
// against failed and concurrent writes, not against power loss. On any failure the
// temporary is removed, whatever was at `path` is left as it was, and InputError
// "'<path>': could not be written (<reason>)" carries the system's reason.
void writeFileAtomically(const std::string& path, std::span<const char> bytes);

// The same, written piece by piece (a file streamed as a run goes, regions.json): the
// temporary made at construction, appended to by write(), renamed over `path` by
// commit(); removed if never committed. Errors as writeFileAtomically's, the
// temporary removed with them.
class AtomicFile {
 public:
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(std::span<const char> bytes);
  void commit();

 private:
  [[noreturn]] void fail(int error);

  std::string path_, temporary_;
  int fd_ = -1;
};

// Checks, before a command does its work, that writeFileAtomically(path, ...) could
// create its temporary: `path`'s folder exists, is a folder and is writable, and
// `path` itself is not a folder. InputError worded as writeFileAtomically's.
void checkWritable(const std::string& path);

}  // namespace facsimile::io
