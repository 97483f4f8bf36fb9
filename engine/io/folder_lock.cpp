#include "io/folder_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "core/error.h"
#include "io/output_folder.h"

namespace facsimile::io {

namespace fs = std::filesystem;

FolderLock::FolderLock(const std::string& folder, const std::string& option) : folder_(folder) {
  checkOutputFolder(folder, option);
  const std::string name = option + " '" + folder + "'";
  std::error_code ec;
  made_ = !fs::exists(folder, ec);
  fs::create_directories(folder, ec);
  if (!fs::is_directory(folder, ec)) throw InputError(name + ": cannot create the folder");
  file_ = (fs::path(folder) / kFileName).string();
  fd_ = ::open(file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    const std::string why = std::strerror(errno);
    if (made_) fs::remove(folder, ec);
    throw InputError(name + ": cannot lock the folder (" + why + ")");
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    fd_ = -1;
    throw InputError(name + ": another facsimile run is writing into this folder");
  }
}

FolderLock::~FolderLock() {
  if (fd_ < 0) return;
  std::error_code ec;
  // Removed before it is unlocked: the folder is left holding the run's outputs alone.
  fs::remove(file_, ec);
  ::close(fd_);
  if (made_ && fs::is_empty(folder_, ec)) fs::remove(folder_, ec);
}

}  // namespace facsimile::io
