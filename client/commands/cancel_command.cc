// `pumatune cancel JOB [--reason S]`: cancels a job (a finished one is left as it is) and prints
// its state, or with --json the Job.
#include <iostream>
#include <memory>
#include <string>

#include "client/commands/registry.h"
#include "client/output/job_state.h"
#include "client/output/proto_json.h"
#include "client/rpc/connection.h"
#include "client/rpc/coordinator_client.h"
#include "client/rpc/job_target.h"

namespace pumatune::cli {
namespace {

struct CancelOptions {
  std::string job;
  std::string reason;
  bool json = false;
  ConnectionOptions connection;
};

absl::Status RunCancel(const CancelOptions& o) {
  const absl::StatusOr<JobTarget> target = OpenJobTarget(o.job, o.connection);
  if (!target.ok()) return target.status();
  const absl::StatusOr<v1::Job> job = target->client.Cancel(target->id, o.reason);
  if (!job.ok()) return target->client.connection().Error(job.status(), o.job);
  if (o.json) {
    std::cout << ProtoToJson(*job).dump(2) << "\n";
  } else {
    std::cout << "job " << job->id() << " " << StateName(job->state()) << "\n";
  }
  return absl::OkStatus();
}

}  // namespace

Command AddCancelCommand(CLI::App& app) {
  CLI::App* cancel = app.add_subcommand("cancel", "Cancel a job");
  auto o = std::make_shared<CancelOptions>();
  cancel->add_option("JOB", o->job, "Job id")->required();
  cancel->add_option("--reason", o->reason,
                     "Stored with the transition (default: cancelled by "
                     "client)");
  cancel->add_flag("--json", o->json, "Print the Job as JSON");
  AddConnectionFlags(*cancel, o->connection);
  return {cancel, [o]() { return RunCancel(*o); }};
}

}  // namespace pumatune::cli
