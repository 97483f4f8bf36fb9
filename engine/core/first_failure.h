// Finishing several files, each tried whatever happened to the others (a video that
// failed to close leaves the rest to be written), and the first failure reported
// after them all: the one line the user sees names the first file that went wrong.
#pragma once

#include <exception>
#include <optional>

#include "core/error.h"

namespace facsimile {

class FirstFailure {
 public:
  template <typename Step>
  void attempt(Step&& step) {
    try {
      step();
    } catch (const InputError& e) {
      if (!first_) first_ = e;
    } catch (const std::exception& e) {
      if (!first_) first_ = InputError(e.what());
    }
  }
  // Throws the first failure, if there was one.
  void rethrow() const {
    if (first_) throw *first_;
  }

 private:
  std::optional<InputError> first_;
};

}  // namespace facsimile
