#include "gpu/validation.h"

#include <cstdlib>
#include <cstring>

namespace facsimile::gpu {

void ValidationCounter::recordError(const std::string& message) {
  ++errors_;
  std::lock_guard lock(mutex_);
  lastError_ = message;
}

void ValidationCounter::recordWarning(const std::string&) { ++warnings_; }

std::string ValidationCounter::lastError() const {
  std::lock_guard lock(mutex_);
  return lastError_;
}

bool validationRequestedByEnvironment() {
  const char* value = std::getenv("FACSIMILE_VALIDATE");
  return value != nullptr && std::strcmp(value, "0") != 0 && value[0] != '\0';
}

}  // namespace facsimile::gpu
