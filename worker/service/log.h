// One line per event on stderr, prefixed with the program name; whole lines from any thread.
#pragma once

#include <iostream>
#include <mutex>

#include "absl/strings/string_view.h"

namespace pumatune::worker {

inline void Log(absl::string_view line) {
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  std::cerr << "pumatune-worker: " << line << std::endl;
}

}  // namespace pumatune::worker
