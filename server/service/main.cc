// pumatune-coordinator: parses its flags and runs the coordinator.
#include <signal.h>

#include <cstdio>
#include <optional>

#include "server/service/coordinator_options.h"
#include "server/service/coordinator_server.h"
#include "worker/sim/portable_libm.h"

int main(int argc, char** argv) {
  pumatune::sim::UsePortableLibm(argv);  // libm as on every other machine (portable_libm.h)
  // Blocked here, before any thread starts, so that RunCoordinator alone receives them.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  pumatune::server::CoordinatorOptions options;
  if (std::optional<int> exit_code =
          pumatune::server::ParseCoordinatorOptions(argc, argv, options)) {
    return *exit_code;
  }
  if (absl::Status s = pumatune::server::RunCoordinator(options); !s.ok()) {
    std::fprintf(stderr, "pumatune-coordinator: %s\n", std::string(s.message()).c_str());
    return s.code() == absl::StatusCode::kInvalidArgument ? 2 : 1;
  }
  return 0;
}
