#include "io/disk_reserve.h"

#include <fcntl.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <filesystem>

namespace facsimile::io {

std::optional<std::uint64_t> freeBytes(const std::string& folder) {
  struct statvfs disk {};
  if (::statvfs(folder.c_str(), &disk) != 0) return std::nullopt;
  return static_cast<std::uint64_t>(disk.f_bavail) * disk.f_frsize;
}

DiskReserve::DiskReserve(const std::string& folder) {
  // Unnamed from the start, so that no run, however it ends (SIGKILL included),
  // leaves a file behind: the blocks go back when the descriptor closes.
  fd_ = ::open(folder.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
  if (fd_ >= 0) return;
  // A file system without O_TMPFILE: a name of our own, unlinked at once.
  const std::string name =
      (std::filesystem::path(folder) / (".facsimile.reserve-" + std::to_string(::getpid()))).string();
  fd_ = ::open(name.c_str(), O_CREAT | O_EXCL | O_RDWR | O_CLOEXEC, 0600);
  if (fd_ >= 0) ::unlink(name.c_str());
}

DiskReserve::~DiskReserve() { release(); }

bool DiskReserve::growTo(std::uint64_t bytes) {
  if (fd_ < 0) return false;
  if (bytes <= size_) return true;
  // posix_fallocate allocates the blocks (a sparse file would hold none); a disk
  // without room for them all leaves the reserve as it was.
  if (::posix_fallocate(fd_, 0, static_cast<off_t>(bytes)) != 0) {
    if (::ftruncate(fd_, static_cast<off_t>(size_)) != 0) release();
    return false;
  }
  size_ = bytes;
  return true;
}

void DiskReserve::release() {
  if (fd_ < 0) return;
  ::close(fd_);
  fd_ = -1;
  size_ = 0;
}

}  // namespace facsimile::io
