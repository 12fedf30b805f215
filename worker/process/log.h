// One line per event on stderr, prefixed with the program's name; whole lines from any thread.
// Every pumatune binary logs through it.
#pragma once

#include <iostream>
#include <string>

#include "absl/base/const_init.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/mutex.h"

namespace pumatune::process {

// The name each line starts with ("pumatune-worker"): set once in main, before a thread logs.
inline std::string& LogName() {
  static std::string* name = new std::string("pumatune");
  return *name;
}

inline void Log(absl::string_view line) {
  ABSL_CONST_INIT static absl::Mutex mutex(absl::kConstInit);
  absl::MutexLock lock(&mutex);
  std::cerr << LogName() << ": " << line << std::endl;
}

}  // namespace pumatune::process
