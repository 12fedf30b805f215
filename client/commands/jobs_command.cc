// `pumatune jobs [--state S] [--name S] [--limit N]`: lists jobs, newest first, as a table or with
// --json as {"jobs": [Job, ...]}.
#include <iostream>
#include <memory>
#include <string>

#include "absl/strings/str_cat.h"
#include "client/commands/registry.h"
#include "client/output/job_state.h"
#include "client/output/job_summary.h"
#include "client/output/proto_json.h"
#include "client/output/text_table.h"
#include "client/rpc/connection.h"
#include "client/rpc/coordinator_client.h"

namespace pumatune::cli {
namespace {

struct JobsOptions {
  std::string state;
  std::string name;
  uint32_t limit = 20;
  bool json = false;
  ConnectionOptions connection;
};

absl::Status RunJobs(const JobsOptions& o) {
  v1::ListJobsRequest request;
  if (!o.state.empty()) {
    const absl::StatusOr<v1::JobState> state = ParseState(o.state);
    if (!state.ok()) return state.status();
    request.set_state(*state);
  }
  request.set_name(o.name);
  const absl::StatusOr<CoordinatorClient> client = CoordinatorClient::Open(o.connection);
  if (!client.ok()) return client.status();
  const absl::StatusOr<std::vector<v1::Job>> jobs = client->ListJobs(request, o.limit);
  if (!jobs.ok()) return client->connection().Error(jobs.status());

  if (o.json) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const v1::Job& job : *jobs) list.push_back(ProtoToJson(job));
    std::cout << nlohmann::ordered_json{{"jobs", list}}.dump(2) << "\n";
    return absl::OkStatus();
  }
  TextTable table({"id", "name", "state", "generation", "best", "created (UTC)"});
  for (const v1::Job& job : *jobs) {
    table.AddRow({absl::StrCat(job.id()),
                  job.damage().empty() ? job.spec().name() : "(damaged: pumatune show tells)",
                  StateName(job.state()), GenerationProgress(job), BestFitness(job),
                  FormatTimestamp(job.created_at())});
  }
  std::cout << table.Format();
  return absl::OkStatus();
}

}  // namespace

Command AddJobsCommand(CLI::App& app) {
  CLI::App* jobs = app.add_subcommand("jobs", "List jobs, newest first");
  auto o = std::make_shared<JobsOptions>();
  jobs->add_option("--state", o->state,
                   "Only jobs in this state: queued, running, succeeded, failed, cancelled");
  jobs->add_option("--name", o->name, "Only jobs of exactly this name");
  jobs->add_option("--limit", o->limit, "At most this many jobs; 0: all")->capture_default_str();
  jobs->add_flag("--json", o->json, "Print {\"jobs\": [Job, ...]} as JSON");
  AddConnectionFlags(*jobs, o->connection);
  return {jobs, [o]() { return RunJobs(*o); }};
}

}  // namespace pumatune::cli
