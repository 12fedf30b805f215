// `pumatune watch JOB`: follows a job to its end: a progress bar, the ETA and a per-island table,
// redrawn in place on a terminal; elsewhere (a pipe, a file) one line per generation with the
// evaluations, the best and the ETA (client/output/watch_view.h); --json prints one JSON object
// per stream message. Exit code 0 only if the job SUCCEEDED.
#include <iostream>
#include <memory>
#include <string>

#include "client/commands/registry.h"
#include "client/rpc/connection.h"
#include "client/rpc/job_target.h"
#include "client/rpc/job_watch.h"

namespace pumatune::cli {
namespace {

struct WatchOptions {
  std::string job;
  bool json = false;
  ConnectionOptions connection;
};

absl::Status RunWatch(const WatchOptions& o) {
  const absl::StatusOr<JobTarget> target = OpenJobTarget(o.job, o.connection);
  if (!target.ok()) return target.status();
  return WatchJobToEnd(target->client, target->id, ChooseWatchOutput(o.json), std::cout);
}

}  // namespace

Command AddWatchCommand(CLI::App& app) {
  CLI::App* watch = app.add_subcommand("watch", "Follow a job's progress until it ends");
  auto o = std::make_shared<WatchOptions>();
  watch->add_option("JOB", o->job, "Job id")->required();
  watch->add_flag("--json", o->json,
                  "One JSON object per line: {\"snapshot\": Job}, then {\"event\": JobEvent}");
  AddConnectionFlags(*watch, o->connection);
  return {watch, [o]() { return RunWatch(*o); }};
}

}  // namespace pumatune::cli
