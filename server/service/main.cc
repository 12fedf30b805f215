// pumatune-coordinator: parses its flags, starts the coordinator, and stops it at SIGTERM or
// SIGINT; SIGHUP (a closed terminal, a reload by habit) is logged and changes nothing.
#include <signal.h>

#include <cstdio>
#include <memory>
#include <optional>

#include "absl/strings/str_cat.h"
#include "absl/synchronization/notification.h"
#include "server/service/coordinator.h"
#include "server/service/coordinator_options.h"
#include "worker/process/log.h"
#include "worker/process/stop_signals.h"
#include "worker/sim/portable_libm.h"

int main(int argc, char** argv) {
  using pumatune::process::Log;
  pumatune::sim::UsePortableLibm(argv);  // libm as on every other machine (portable_libm.h)
  // Before any thread exists, so that only the signal thread takes them.
  pumatune::process::BlockStopSignals();
  pumatune::process::LogName() = "pumatune-coordinator";

  pumatune::server::CoordinatorOptions options;
  if (std::optional<int> exit_code =
          pumatune::server::ParseCoordinatorOptions(argc, argv, options)) {
    return *exit_code;
  }
  absl::StatusOr<std::unique_ptr<pumatune::server::Coordinator>> coordinator =
      pumatune::server::Coordinator::Start(options);
  if (!coordinator.ok()) {
    Log(coordinator.status().message());
    return coordinator.status().code() == absl::StatusCode::kInvalidArgument ? 2 : 1;
  }
  std::printf("%s\n", (*coordinator)->ListeningLine().c_str());
  std::fflush(stdout);

  absl::Notification stop;
  int stop_signal = 0;  // written before stop is notified, read after
  pumatune::process::StopSignalThread signals([&](int signo) {
    if (signo == SIGHUP) {
      Log("SIGHUP ignored, still serving (SIGTERM stops)");
    } else if (!stop.HasBeenNotified()) {
      stop_signal = signo;
      stop.Notify();
    }
  });
  stop.WaitForNotification();
  // NOT_SERVING before the line that says so.
  (*coordinator)->Stop(absl::StrCat("signal ", stop_signal));
  return 0;
}
