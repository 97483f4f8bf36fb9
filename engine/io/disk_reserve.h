// Room on a disk kept back for later: an unnamed file in a folder holding allocated
// blocks, given back to the disk by release(). A run that fills the disk part-way
// releases it, so that what it writes to finish its files after that (a video's
// index, the glTF written at the end, aus.png) has room (issue 21: on a full disk
// every video was left without its index and removed).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace facsimile::io {

// The bytes an unprivileged writer may still use on the disk holding `folder`;
// nothing where the system does not say.
std::optional<std::uint64_t> freeBytes(const std::string& folder);

class DiskReserve {
 public:
  // Holds nothing until growTo(). Where `folder` cannot hold such a file, the reserve
  // stays empty: it is a margin, never a reason to refuse a run.
  explicit DiskReserve(const std::string& folder);
  ~DiskReserve();
  DiskReserve(const DiskReserve&) = delete;
  DiskReserve& operator=(const DiskReserve&) = delete;

  // Allocates up to `bytes` in all; false, keeping what it holds, where the disk
  // has no room for that or the reserve was released.
  bool growTo(std::uint64_t bytes);
  // Gives the blocks back to the disk; the reserve holds nothing from then on.
  void release();
  [[nodiscard]] std::uint64_t size() const { return size_; }

 private:
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

}  // namespace facsimile::io
