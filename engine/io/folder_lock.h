// One run at a time into an output folder: two `track` runs writing one folder left
// interleaved CSVs and videos whose index claimed frames they did not hold. The lock
// is an flock(2) on a hidden file in the folder, so it goes with the process that
// holds it, however that process ends.
#pragma once

#include <string>

namespace facsimile::io {

class FolderLock {
 public:
  // Makes `folder` (and its parents) if missing and locks it; refuses (InputError,
  // one line naming it after `option`) a folder another run holds, or one that cannot
  // be made.
  explicit FolderLock(const std::string& folder, const std::string& option = "-o");
  // Unlocks; a folder this lock made and nothing was written into is removed again,
  // so a run refused before its first output leaves no trace.
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  // The lock file's name inside the folder.
  static constexpr const char* kFileName = ".facsimile.lock";

 private:
  std::string folder_, file_;
  int fd_ = -1;
  bool made_ = false;
};

}  // namespace facsimile::io
