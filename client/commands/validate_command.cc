// `pumatune validate JOB [--json]`: a succeeded MRAC tuning job's best on the validation set
// (worker/sim/validation.h), as the coordinator stored it; `pumatune validate --gains FILE`
// runs the same set in process, with the gains file's adaptation law.
#include <iostream>
#include <memory>
#include <string>

#include "absl/strings/str_cat.h"
#include "client/commands/registry.h"
#include "client/files/gains_file.h"
#include "client/output/proto_json.h"
#include "client/output/validation_table.h"
#include "client/rpc/connection.h"
#include "client/rpc/coordinator_client.h"
#include "client/rpc/job_target.h"
#include "worker/problems/validation_runs.h"
#include "worker/robot/puma560.h"

namespace pumatune::cli {
namespace {

struct ValidateOptions {
  std::string job;
  std::string gains;
  std::string model = "puma560-akb";
  bool json = false;
  ConnectionOptions connection;
};

absl::StatusOr<v1::Validation> InProcess(const ValidateOptions& o) {
  absl::StatusOr<robot::Model> model = robot::MakeModel(o.model);
  if (!model.ok())
    return absl::InvalidArgumentError(absl::StrCat("--model: ", model.status().message()));
  absl::StatusOr<control::MracGains> gains = ReadGainsFile(o.gains);
  if (!gains.ok()) return gains.status();
  absl::StatusOr<control::AdaptationOptions> adaptation = ReadGainsAdaptation(o.gains);
  if (!adaptation.ok()) return adaptation.status();
  sim::SimOptions options;
  options.adaptation = *adaptation;
  return problems::ValidateGains(*model, *gains, options);
}

absl::StatusOr<v1::Validation> OnCoordinator(const ValidateOptions& o) {
  const absl::StatusOr<JobTarget> target = OpenJobTarget(o.job, o.connection);
  if (!target.ok()) return target.status();
  absl::StatusOr<v1::Validation> validation = target->client.GetValidation(target->id);
  if (!validation.ok()) return target->client.connection().Error(validation.status(), o.job);
  return validation;
}

absl::Status RunValidate(const ValidateOptions& o) {
  if (o.job.empty() == o.gains.empty()) {
    return absl::InvalidArgumentError("expected a job id (JOB) or --gains FILE, not both");
  }
  absl::StatusOr<v1::Validation> validation = o.job.empty() ? InProcess(o) : OnCoordinator(o);
  if (!validation.ok()) return validation.status();
  if (o.json) {
    std::cout << ProtoToJson(*validation).dump(2) << "\n";
  } else {
    std::cout << ValidationTable(*validation);
  }
  return absl::OkStatus();
}

}  // namespace

Command AddValidateCommand(CLI::App& app) {
  CLI::App* validate = app.add_subcommand(
      "validate",
      "A tuned controller on the validation set: 3 scenarios x {unlimited, Table 4} x payload "
      "{0, 1.25, 2.5 kg} x friction {0.8, 1.2}, plus a 20 s sinusoid");
  auto o = std::make_shared<ValidateOptions>();
  validate->add_option("JOB", o->job, "A succeeded MRAC tuning job's id");
  validate->add_option("--gains", o->gains,
                       "Validate this gains file (with its adaptation law) in process instead");
  validate->add_option("--model", o->model, "With --gains: the robot model")->capture_default_str();
  validate->add_flag("--json", o->json, "Print the Validation as JSON");
  AddConnectionFlags(*validate, o->connection);
  return {validate, [o]() { return RunValidate(*o); }};
}

}  // namespace pumatune::cli
