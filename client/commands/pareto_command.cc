// `pumatune pareto JOB [--generation G] [--pick knee|W1,W2,...] [--csv | --json]`: the Pareto
// front of a multi-objective (NSGA-II) job's generation (client/output/pareto_rows.h).
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "client/args/job_id.h"
#include "client/args/pick_arg.h"
#include "client/commands/registry.h"
#include "client/output/pareto_rows.h"
#include "client/rpc/connection.h"
#include "client/rpc/coordinator_client.h"

namespace pumatune::cli {
namespace {

struct ParetoOptions {
  std::string job;
  std::optional<uint32_t> generation;
  std::string pick = "knee";
  bool csv = false;
  bool json = false;
  ConnectionOptions connection;
};

absl::Status RunPareto(const ParetoOptions& o) {
  const absl::StatusOr<int64_t> id = ParseJobId(o.job);
  if (!id.ok()) return id.status();
  v1::GetParetoFrontRequest request;
  request.set_job_id(*id);
  if (o.generation) request.set_generation(*o.generation);
  if (absl::Status s = ParsePick(o.pick, request); !s.ok()) return s;
  const absl::StatusOr<CoordinatorClient> client = CoordinatorClient::Open(o.connection);
  if (!client.ok()) return client.status();
  const absl::StatusOr<v1::GetParetoFrontResponse> front = client->GetParetoFront(request);
  if (!front.ok()) return client->connection().Error(front.status(), o.job);
  if (o.json) {
    std::cout << ParetoJson(*id, *front, PickLabel(request)).dump(2) << "\n";
  } else {
    std::cout << (o.csv ? ParetoCsv(*front) : ParetoTable(*id, *front, PickLabel(request)));
  }
  return absl::OkStatus();
}

}  // namespace

Command AddParetoCommand(CLI::App& app) {
  CLI::App* pareto = app.add_subcommand(
      "pareto", "The Pareto front of a multi-objective (NSGA-II) job, and the point --pick takes");
  auto o = std::make_shared<ParetoOptions>();
  pareto->add_option("JOB", o->job, "Job id")->required();
  pareto->add_option("--generation", o->generation, "Generation (default: the last committed)");
  pareto->add_option("--pick", o->pick,
                     "knee (default), or one weight per objective: the point minimising the "
                     "weighted sum of the objectives normalised over the front");
  CLI::Option* csv = pareto->add_flag("--csv", o->csv, "Print CSV with a header, genes included");
  CLI::Option* json = pareto->add_flag("--json", o->json, "Print JSON, genes included");
  csv->excludes(json);
  AddConnectionFlags(*pareto, o->connection);
  return {pareto, [o]() { return RunPareto(*o); }};
}

}  // namespace pumatune::cli
