// One line per event on stderr, prefixed with the program name; whole lines from any thread.
#pragma once

#include <iostream>

#include "absl/base/const_init.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/mutex.h"

namespace pumatune::worker {

inline void Log(absl::string_view line) {
  ABSL_CONST_INIT static absl::Mutex mutex(absl::kConstInit);
  absl::MutexLock lock(&mutex);
  std::cerr << "pumatune-worker: " << line << std::endl;
}

}  // namespace pumatune::worker
