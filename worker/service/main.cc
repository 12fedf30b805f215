// pumatune-worker: evaluates candidates for a pumatune coordinator (SPEC 7 Workers).
#include "worker/process/log.h"
#include "worker/process/stop_signals.h"
#include "worker/service/run_worker.h"
#include "worker/service/worker_options.h"
#include "worker/sim/portable_libm.h"

int main(int argc, char** argv) {
  pumatune::sim::UsePortableLibm(argv);  // libm as on every other machine (portable_libm.h)
  // Before any thread exists, so that only the signal thread takes SIGTERM and SIGINT.
  pumatune::process::BlockStopSignals();
  pumatune::process::LogName() = "pumatune-worker";
  pumatune::worker::WorkerOptions options;
  if (std::optional<int> exit_code = pumatune::worker::ParseWorkerOptions(argc, argv, options)) {
    return *exit_code;
  }
  return pumatune::worker::RunWorker(options);
}
