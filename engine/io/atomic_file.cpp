#include "io/atomic_file.h"

#include <fcntl.h>
#include <sys/types.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <filesystem>
#include <string>
#include <system_error>

#include "core/error.h"

namespace facsimile::io {

namespace {

namespace fs = std::filesystem;

// With the pid, tells apart the temporaries of writes running at once in threads of
// this process and in other processes.
std::atomic<unsigned long> temporaryCounter{0};

// A name too long for a temporary would fail with a reason about a name the user
// never gave; the pid and counter keep a shortened one unique.
constexpr std::size_t kMaxNameInTemporary = 200;
// Only a stale temporary of a dead process with a recycled pid can collide.
constexpr int kMaxCollisions = 100;

[[noreturn]] void fail(const std::string& path, const std::string& reason) {
  throw InputError("'" + path + "': could not be written (" + reason + ")");
}

std::string reasonOf(int error) { return std::generic_category().message(error); }

// Writes all of `bytes`; returns 0 or the errno of the failure.
int writeAll(int fd, std::span<const char> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno;
    if (n == 0) return EIO;  // a regular file never accepts nothing; do not spin
    done += static_cast<std::size_t>(n);
  }
  return 0;
}

}  // namespace

AtomicFile::AtomicFile(const std::string& path) : path_(path) {
  const fs::path target(path);
  const std::string name = target.filename().string();
  if (name.empty() || name == "." || name == "..") io::fail(path, "not a file name");
  for (int attempt = 0; fd_ < 0; ++attempt) {
    // Appended piece by piece: GCC 12 reads `"." + std::string` as an overlapping
    // memcpy (a known false -Wrestrict) on every build.
    std::string temporaryName = ".";
    temporaryName += name.substr(0, kMaxNameInTemporary);
    temporaryName += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(temporaryCounter++);
    temporary_ = (target.parent_path() / temporaryName).string();
    fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ < 0 && !(errno == EEXIST && attempt < kMaxCollisions)) io::fail(path, reasonOf(errno));
  }
}

AtomicFile::~AtomicFile() {
  if (fd_ < 0) return;
  ::close(fd_);
  ::unlink(temporary_.c_str());
}

void AtomicFile::fail(int error) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(temporary_.c_str());
  io::fail(path_, reasonOf(error));
}

void AtomicFile::write(std::span<const char> bytes) {
  if (fd_ < 0) throw Error("'" + path_ + "': written after it was committed or failed");
  if (const int error = writeAll(fd_, bytes); error != 0) {
    // Whatever part of `bytes` reached the file is taken back (shortening needs no
    // room on a full disk).
    if (!truncate(size_)) fail(error);
    io::fail(path_, reasonOf(error));
  }
  size_ += bytes.size();
}

bool AtomicFile::truncate(std::uint64_t bytes) {
  if (fd_ < 0 || bytes > size_) return false;
  const auto length = static_cast<off_t>(bytes);
  // Shortening needs no room on the disk; the offset follows, so the next write
  // starts at the cut.
  if (::ftruncate(fd_, length) != 0 || ::lseek(fd_, length, SEEK_SET) != length) return false;
  size_ = bytes;
  return true;
}

void AtomicFile::commit() {
  if (fd_ < 0) throw Error("'" + path_ + "': committed twice, or after it failed");
  // close() reports deferred write errors (NFS, quotas), so it counts as part of writing.
  const int closed = ::close(fd_);
  fd_ = -1;
  if (closed != 0) fail(errno);
  if (::rename(temporary_.c_str(), path_.c_str()) != 0) fail(errno);
}

void writeFileAtomically(const std::string& path, std::span<const char> bytes) {
  AtomicFile file(path);
  file.write(bytes);
  file.commit();
}

void checkWritable(const std::string& path) {
  std::error_code ec;
  const fs::path target(path);
  const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  if (!fs::exists(folder, ec)) fail(path, "folder '" + folder.string() + "' does not exist");
  if (!fs::is_directory(folder, ec)) fail(path, "'" + folder.string() + "' is not a folder");
  if (::access(folder.c_str(), W_OK | X_OK) != 0) fail(path, reasonOf(errno));
  if (fs::is_directory(target, ec)) fail(path, "it is a folder");
}

}  // namespace facsimile::io
