// `pumatune model fk|jacobian|rne|mass|gravity|accel`: one query of a robot model (SPEC 1.3, 8),
// printed as a table or, with --json, as one object keyed by what it computed.
#include <iostream>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "absl/strings/str_join.h"
#include "client/args/vector_arg.h"
#include "client/commands/registry.h"
#include "client/model/model_queries.h"
#include "nlohmann/json.hpp"
#include "worker/robot/puma560.h"

namespace pumatune::cli {
namespace {

struct ModelOptions {
  std::string model = std::string(robot::kPuma560Akb);
  std::string q;
  std::string qd = "0,0,0,0,0,0", qdd = "0,0,0,0,0,0", tau = "0,0,0,0,0,0";
  bool no_friction = false;
  bool no_armature = false;
  bool json = false;
};

// Adds one query's subcommand with the options it reads, bound to the shared `options`.
CLI::App* AddQuery(CLI::App& parent, const ModelQuerySpec& spec, ModelOptions& options) {
  CLI::App* sub = parent.add_subcommand(spec.name, spec.description);
  sub->add_option("--model", options.model,
                  "Robot model: " + absl::StrJoin(robot::ModelNames(), ", "))
      ->capture_default_str();
  sub->add_option("--q", options.q, "Joint angles q, 6 comma-separated values, rad")->required();
  if (spec.reads_qd) {
    sub->add_option("--qd", options.qd, "Joint velocities qd, rad/s")->capture_default_str();
  }
  if (spec.reads_qdd) {
    sub->add_option("--qdd", options.qdd, "Joint accelerations qdd, rad/s²")->capture_default_str();
  }
  if (spec.reads_tau) {
    sub->add_option("--tau", options.tau, "Joint torques tau, N·m")->capture_default_str();
  }
  if (spec.uses_friction) sub->add_flag("--no-friction", options.no_friction, "Without friction");
  if (spec.uses_armature) {
    sub->add_flag("--no-armature", options.no_armature, "Without rotor armature in M");
  }
  sub->add_flag("--json", options.json, "Print one JSON object");
  return sub;
}

absl::Status RunQuery(ModelQuery query, const ModelOptions& options) {
  ModelInputs in;
  for (auto [flag, text, target] :
       {std::tuple{"--q", &options.q, &in.q}, std::tuple{"--qd", &options.qd, &in.qd},
        std::tuple{"--qdd", &options.qdd, &in.qdd}, std::tuple{"--tau", &options.tau, &in.tau}}) {
    absl::StatusOr<robot::Vector6> v = ParseVector6(flag, *text);
    if (!v.ok()) return v.status();
    *target = *v;
  }
  const absl::StatusOr<robot::Model> model =
      robot::MakeModel(options.model, {!options.no_friction, !options.no_armature});
  if (!model.ok()) return model.status();

  const std::vector<Quantity> quantities = EvaluateModelQuery(*model, query, in);
  if (options.json) {
    nlohmann::ordered_json out = {{"model", options.model}};
    for (const Quantity& quantity : quantities) out[quantity.key] = QuantityToJson(quantity);
    std::cout << out.dump() << "\n";
  } else {
    std::cout << "model " << options.model << "\n";
    for (const Quantity& quantity : quantities) std::cout << "\n" << FormatQuantity(quantity);
  }
  return absl::OkStatus();
}

}  // namespace

Command AddModelCommand(CLI::App& app) {
  CLI::App* model = app.add_subcommand(
      "model", "Query a robot model: forward kinematics, Jacobian, inverse and forward dynamics");
  model->require_subcommand(1);
  auto options = std::make_shared<ModelOptions>();
  std::vector<std::pair<CLI::App*, ModelQuery>> queries;
  for (const ModelQuerySpec& spec : ModelQuerySpecs()) {
    queries.emplace_back(AddQuery(*model, spec, *options), spec.query);
  }
  return {model, [options, queries]() {
            for (const auto& [sub, query] : queries) {
              if (sub->parsed()) return RunQuery(query, *options);
            }
            return absl::InvalidArgumentError("model: a query is required");
          }};
}

}  // namespace pumatune::cli
