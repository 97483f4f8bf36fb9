// Writing a whole file so that readers of its name only ever see the old contents or
// the complete new ones, never a half-written file: every engine output goes through here.
#pragma once

#include <cstdint>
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
// commit(); removed if never committed. Errors as writeFileAtomically's. A write that
// fails (a full disk) leaves the temporary as it was before that write, so that its
// writer can still end it whole and commit; where the system will not take the
// write's part back, the temporary is removed and writable() is false.
class AtomicFile {
 public:
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(std::span<const char> bytes);
  // Whether write() and commit() can still be called: not after a commit or a
  // failure that removed the temporary.
  [[nodiscard]] bool writable() const { return fd_ >= 0; }
  // The bytes written so far.
  [[nodiscard]] std::uint64_t size() const { return size_; }
  // Takes the file back to its first `bytes` (a part its writer takes back, as a
  // frame the run's other files could not keep); later writes follow them. False
  // where the system would not (the file stays as it was), or after a failure.
  bool truncate(std::uint64_t bytes);
  void commit();

 private:
  [[noreturn]] void fail(int error);

  std::string path_, temporary_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

// Checks, before a command does its work, that writeFileAtomically(path, ...) could
// create its temporary: `path`'s folder exists, is a folder and is writable, and
// `path` itself is not a folder. InputError worded as writeFileAtomically's.
void checkWritable(const std::string& path);

}  // namespace facsimile::io
