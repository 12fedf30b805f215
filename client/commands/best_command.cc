// `pumatune best JOB [--pick knee|W1,W2,...] [--json] [-o FILE]`: the best genome of a job, or
// with --pick the point of a multi-objective job's last Pareto front it names, as a gains file
// that `pumatune simulate --gains` reads (client/rpc/best_gains.h): written to FILE with -o,
// printed with --json; otherwise its fitness and a table of its genes.
#include <iostream>
#include <memory>
#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "client/args/pick_arg.h"
#include "client/commands/registry.h"
#include "client/files/gains_file.h"
#include "client/output/fitness_text.h"
#include "client/output/pareto_rows.h"
#include "client/output/text_table.h"
#include "client/rpc/best_gains.h"
#include "client/rpc/connection.h"
#include "client/rpc/coordinator_client.h"
#include "client/rpc/job_target.h"

namespace pumatune::cli {
namespace {

struct BestOptions {
  std::string job;
  bool json = false;
  std::string output;
  std::string pick;  // Empty: the best by fitness.
  ConnectionOptions connection;
};

// The point of the last Pareto front that `pick` names, as GetBest would return a best, with the
// pick and the point's objectives for the gains file's annotations.
absl::StatusOr<v1::GetBestResponse> PickedBest(const CoordinatorClient& client, int64_t job_id,
                                               const BestOptions& o,
                                               nlohmann::ordered_json& annotations) {
  v1::GetParetoFrontRequest request;
  request.set_job_id(job_id);
  if (absl::Status s = ParsePick(o.pick, request); !s.ok()) return s;
  const absl::StatusOr<v1::GetParetoFrontResponse> called = client.GetParetoFront(request);
  if (!called.ok()) return client.connection().Error(called.status(), o.job);
  const v1::GetParetoFrontResponse& front = *called;
  const v1::ParetoPoint& point = front.points(static_cast<int>(front.picked()));
  v1::GetBestResponse best;
  *best.mutable_best() = point.individual();
  *best.mutable_gains() = point.gains();
  *best.mutable_gene_names() = front.gene_names();
  best.set_parameterization(front.parameterization());
  if (front.has_adaptation()) *best.mutable_adaptation() = front.adaptation();
  annotations["pick"] = PickLabel(request);
  for (int j = 0; j < point.objectives_size(); ++j) {
    annotations["objectives"][front.objective_names(j)] = point.objectives(j);
  }
  if (point.violation() > 0) annotations["violation"] = point.violation();
  return best;
}

// The gains are an MRAC tuning job's (BestGainsOf), whose fitness encodes a hard violation.
void PrintBest(const nlohmann::ordered_json& document) {
  const std::string fitness = FormatFitness(document["fitness"].get<double>(), /*encoded=*/true);
  if (document.contains("pick")) {
    std::cout << "job " << document["job"] << ": the " << document["pick"].get<std::string>()
              << " pick of the Pareto front, fitness " << fitness << " (island "
              << document["island"] << ")";
    for (const auto& [name, value] : document["objectives"].items()) {
      std::cout << ", " << name << " " << FormatNumber(value);
    }
    std::cout << "\n";
  } else {
    std::cout << "job " << document["job"] << ": best fitness " << fitness << " (generation "
              << document["generation"] << ", island " << document["island"] << ")\n";
  }
  if (document.contains("verification")) {
    const nlohmann::ordered_json& v = document["verification"];
    std::cout << (v["verified"].get<bool>() ? "verified" : "UNVERIFIED")
              << ": J = " << FormatNumber(v["fitness_verify"])
              << " at tolerances 100 times tighter, "
              << FormatNumber(100 * v["rel_diff"].get<double>()) << " % from the best's\n";
  }
  TextTable table({"gene", "value"});
  for (const auto& [name, value] : document["genes"].items()) {
    table.AddRow({name, FormatNumber(value)});
  }
  std::cout << table.Format();
}

absl::Status RunBest(const BestOptions& o) {
  const absl::StatusOr<JobTarget> target = OpenJobTarget(o.job, o.connection);
  if (!target.ok()) return target.status();
  const int64_t id = target->id;
  const CoordinatorClient& client = target->client;
  v1::GetBestResponse best;
  nlohmann::ordered_json picked;
  if (o.pick.empty()) {
    absl::StatusOr<v1::GetBestResponse> called = client.GetBest(id);
    if (!called.ok()) return client.connection().Error(called.status(), o.job);
    best = *std::move(called);
  } else {
    absl::StatusOr<v1::GetBestResponse> point = PickedBest(client, id, o, picked);
    if (!point.ok()) return point.status();
    best = *std::move(point);
  }
  absl::StatusOr<BestGains> gains = BestGainsOf(id, best);
  if (!gains.ok()) return gains.status();
  if (!picked.is_null()) {
    gains->annotations["comment"] = absl::StrCat("The ", picked["pick"].get<std::string>(),
                                                 " pick of pumatune job ", id, "'s Pareto front");
    gains->annotations.update(picked);
  }

  if (!o.output.empty()) {
    if (absl::Status written = WriteGainsFile(o.output, gains->gains, gains->annotations);
        !written.ok()) {
      return written;
    }
  }
  const nlohmann::ordered_json document = GainsToJson(gains->gains, gains->annotations);
  if (o.json) {
    std::cout << document.dump(2) << "\n";
  } else {
    PrintBest(document);
  }
  return absl::OkStatus();
}

}  // namespace

Command AddBestCommand(CLI::App& app) {
  CLI::App* best = app.add_subcommand(
      "best", "A job's best gains, as a gains file for `pumatune simulate --gains`");
  auto o = std::make_shared<BestOptions>();
  best->add_option("JOB", o->job, "Job id")->required();
  best->add_flag("--json", o->json, "Print the gains file");
  best->add_option("-o,--output", o->output, "Write the gains file here");
  best->add_option("--pick", o->pick,
                   "A multi-objective job's Pareto point instead: knee, or one weight per "
                   "objective (pumatune pareto shows the front)");
  AddConnectionFlags(*best, o->connection);
  return {best, [o]() { return RunBest(*o); }};
}

}  // namespace pumatune::cli
