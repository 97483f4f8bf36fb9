// Counts what the Khronos validation layer reports, so that tests can fail on any
// validation error (FACSIMILE_VALIDATE=1 turns the layer on; see Context).
#pragma once

#include <atomic>
#include <mutex>
#include <string>

namespace facsimile::gpu {

class ValidationCounter {
 public:
  void recordError(const std::string& message);
  void recordWarning(const std::string& message);

  [[nodiscard]] int errors() const { return errors_.load(); }
  [[nodiscard]] int warnings() const { return warnings_.load(); }
  [[nodiscard]] std::string lastError() const;

 private:
  std::atomic<int> errors_{0};
  std::atomic<int> warnings_{0};
  mutable std::mutex mutex_;
  std::string lastError_;
};

// True when the environment asks for the validation layer (FACSIMILE_VALIDATE=1).
bool validationRequestedByEnvironment();

}  // namespace facsimile::gpu
