// A child process for integration tests: started with posix_spawn, its stdout and stderr in files,
// signalled and reaped with bounded waits, and killed with SIGKILL when destroyed.
#pragma once

#include <sys/types.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"

namespace pumatune::integration {

class Process {
 public:
  // Starts `binary` with `args`, writing stdout to `log_path`.out and stderr to `log_path`.err.
  // The child's environment is the test's without PUMATUNE_* variables, so that only the flags
  // configure it.
  static absl::StatusOr<std::unique_ptr<Process>> Start(const std::string& binary,
                                                        const std::vector<std::string>& args,
                                                        const std::string& log_path);
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  pid_t pid() const { return pid_; }
  const std::string& name() const { return log_path_; }
  bool running();
  void Signal(int signal);

  // The wait status (as waitpid's) once the process has ended, or nullopt after `timeout`.
  std::optional<int> WaitExit(absl::Duration timeout);
  // SIGKILL, then the reap.
  void Kill();

  std::string Stdout() const;
  std::string Stderr() const;
  // The first stdout line that starts with `prefix`, waiting up to `timeout` for it; an error if
  // the process ends first or the time runs out.
  absl::StatusOr<std::string> WaitForLine(absl::string_view prefix, absl::Duration timeout);

 private:
  Process(pid_t pid, std::string log_path) : pid_(pid), log_path_(std::move(log_path)) {}

  pid_t pid_;
  std::optional<int> wait_status_;
  std::string log_path_;
};

// "exit 0", "signal 9", ... for messages.
std::string DescribeWaitStatus(int status);

}  // namespace pumatune::integration
