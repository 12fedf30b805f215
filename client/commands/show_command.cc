// `pumatune show JOB`: a job's spec in brief, its state and times, its generation and best
// fitness; --json prints the Job.
#include <iostream>
#include <memory>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/commands/registry.h"
#include "client/output/best_runs.h"
#include "client/output/job_state.h"
#include "client/output/job_summary.h"
#include "client/output/proto_json.h"
#include "client/rpc/connection.h"
#include "client/rpc/coordinator_client.h"
#include "client/rpc/job_target.h"

namespace pumatune::cli {
namespace {

struct ShowOptions {
  std::string job;
  bool json = false;
  ConnectionOptions connection;
};

// The best's runs (client/output/best_runs.h), or a line saying why not.
std::string BestRuns(const v1::Job& job, const CoordinatorClient& client) {
  const absl::StatusOr<v1::GetBestResponse> best = client.GetBest(job.id());
  if (!best.ok()) {
    return absl::StrCat("  (best runs unavailable: ", best.status().message(), ")\n");
  }
  absl::StatusOr<std::string> table = BestRunsTable(job.spec().mrac(), best->best());
  if (!table.ok())
    return absl::StrCat("  (best runs unavailable: ", table.status().message(), ")\n");
  return *table;
}

void PrintJob(const v1::Job& job) {
  auto field = [](const std::string& name, const std::string& value) {
    std::cout << absl::StrFormat("  %-11s %s\n", name, value);
  };
  std::cout << "job " << job.id() << " \"" << job.spec().name() << "\"\n";
  field("state", StateName(job.state()) + (job.reason().empty() ? "" : ": " + job.reason()));
  field("created", FormatTimestamp(job.created_at()) + " UTC, QUEUED");
  field("updated", FormatTimestamp(job.updated_at()) + " UTC, " + StateName(job.state()));
  field("problem", ProblemSummary(job.spec()));
  field("ga", GaSummary(job.spec()));
  field("stopping", StoppingSummary(job.spec()));
  field("seed", std::to_string(job.spec().seed()) +
                    (job.spec().has_seed_from() ? ", " + SeedSummary(job.spec().seed_from()) : ""));
  field(job.spec().has_path() ? "planned" : "generation", GenerationProgress(job));
  if (job.spec().has_path()) {
    field("points", PathResultSummary(job.path()));
  } else {
    field("best", BestFitness(job));
  }
  if (job.has_verification()) field("verified", VerificationSummary(job.verification()));
}

absl::Status RunShow(const ShowOptions& o) {
  const absl::StatusOr<JobTarget> target = OpenJobTarget(o.job, o.connection);
  if (!target.ok()) return target.status();
  const absl::StatusOr<v1::Job> job = FetchJob(target->client, target->id);
  if (!job.ok()) return job.status();
  if (o.json) {
    std::cout << ProtoToJson(*job).dump(2) << "\n";
  } else {
    PrintJob(*job);
    if (job->spec().has_mrac() && job->has_generation()) {
      std::cout << "best, run by run:\n" << BestRuns(*job, target->client);
    }
  }
  return absl::OkStatus();
}

}  // namespace

Command AddShowCommand(CLI::App& app) {
  CLI::App* show = app.add_subcommand(
      "show",
      "Show a job: spec, state, generation, best fitness (a path job: its points and deviation)");
  auto o = std::make_shared<ShowOptions>();
  show->add_option("JOB", o->job, "Job id")->required();
  show->add_flag("--json", o->json, "Print the Job as JSON");
  AddConnectionFlags(*show, o->connection);
  return {show, [o]() { return RunShow(*o); }};
}

}  // namespace pumatune::cli
