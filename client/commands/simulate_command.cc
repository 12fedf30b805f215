// `pumatune simulate`: runs MRAC gains from a gains file on a scenario, locally (SPEC 2–4, 8), and
// prints the fitness J and the diagnostics; optionally writes the trace as CSV.
#include <iostream>
#include <memory>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "client/commands/registry.h"
#include "client/diagnostics_output.h"
#include "client/gains_file.h"
#include "client/trajectory_file.h"
#include "client/vector_arg.h"
#include "nlohmann/json.hpp"
#include "worker/robot/puma560.h"
#include "worker/sim/scenario.h"
#include "worker/sim/simulator.h"
#include "worker/sim/trace.h"

namespace pumatune::cli {
namespace {

constexpr char kCustom[] = "custom";

struct SimulateOptions {
  std::string gains;
  std::string scenario = "step";
  std::string model = std::string(robot::kPuma560Akb);
  std::string actuators = "unlimited";
  std::string tau_limit;
  std::string trace;
  std::string fitness_reference = "model";
  std::string trajectory;
  double duration = 0;
  bool json = false;
};

// The scenario named by the options: a built-in one, or `custom` from the trajectory CSV.
absl::StatusOr<sim::Scenario> MakeScenario(const SimulateOptions& o, const CLI::App& app,
                                           const robot::Model& model) {
  const bool custom = o.scenario == kCustom;
  if (!custom && (app.count("--trajectory") > 0 || app.count("--duration") > 0)) {
    return absl::InvalidArgumentError("--trajectory, --duration: only with --scenario custom");
  }
  sim::Scenario scenario;
  if (custom) {
    if (o.trajectory.empty()) {
      return absl::InvalidArgumentError("--trajectory: required with --scenario custom");
    }
    absl::StatusOr<TrajectorySamples> samples = ReadTrajectoryCsv(o.trajectory);
    if (!samples.ok()) return samples.status();
    const double duration = app.count("--duration") > 0 ? o.duration : samples->t.back();
    absl::StatusOr<sim::SplineTrajectory> spline =
        sim::SplineTrajectory::Create(samples->t, samples->q);
    if (!spline.ok()) return spline.status();
    scenario = sim::CustomScenario(
        std::make_shared<const sim::SplineTrajectory>(*std::move(spline)), duration);
  } else {
    absl::StatusOr<sim::Scenario> builtin = sim::BuiltinScenario(o.scenario, model.gravity.norm());
    if (!builtin.ok()) {
      std::vector<std::string> names = sim::BuiltinScenarioNames();
      names.push_back(kCustom);
      return absl::InvalidArgumentError(absl::StrCat("--scenario: unknown scenario '", o.scenario,
                                                     "'; expected one of ",
                                                     absl::StrJoin(names, ", ")));
    }
    scenario = *std::move(builtin);
  }

  absl::StatusOr<sim::ActuatorMode> mode = sim::ParseActuatorMode(o.actuators);
  if (!mode.ok()) return mode.status();
  scenario.actuators.mode = *mode;
  if ((*mode == sim::ActuatorMode::kPerJoint) != !o.tau_limit.empty()) {
    return absl::InvalidArgumentError(
        "--tau-limit: required with, and only with, --actuators per-joint");
  }
  if (*mode == sim::ActuatorMode::kPerJoint) {
    absl::StatusOr<robot::Vector6> limit = ParseVector6("--tau-limit", o.tau_limit);
    if (!limit.ok()) return limit.status();
    scenario.actuators.tau_limit = *limit;
  }
  return scenario;
}

absl::Status RunSimulate(const SimulateOptions& o, const CLI::App& app) {
  const absl::StatusOr<control::MracGains> gains = ReadGainsFile(o.gains);
  if (!gains.ok()) return gains.status();
  const absl::StatusOr<robot::Model> model = robot::MakeModel(o.model);
  if (!model.ok()) return model.status();
  const absl::StatusOr<sim::Scenario> scenario = MakeScenario(o, app, *model);
  if (!scenario.ok()) return scenario.status();

  sim::SimOptions options;
  options.fitness_reference = o.fitness_reference == "desired"
                                  ? sim::FitnessReference::kDesired
                                  : sim::FitnessReference::kReferenceModel;
  std::unique_ptr<sim::CsvTraceWriter> trace;
  if (!o.trace.empty()) {
    absl::StatusOr<std::unique_ptr<sim::CsvTraceWriter>> writer =
        sim::CsvTraceWriter::Open(o.trace);
    if (!writer.ok()) return writer.status();
    trace = *std::move(writer);
  }
  const absl::StatusOr<sim::SimResult> result =
      sim::Simulate(*model, *scenario, *gains, options, trace.get());
  if (!result.ok()) return result.status();
  if (trace) {
    if (absl::Status closed = trace->Close(); !closed.ok()) return closed;
  }

  if (o.json) {
    const nlohmann::ordered_json out = {
        {"J", result->J},
        {"scenario", scenario->name},
        {"model", o.model},
        {"actuators", sim::ActuatorModeName(scenario->actuators.mode)},
        {"fitness_reference", o.fitness_reference},
        {"diagnostics", DiagnosticsToJson(result->diagnostics)}};
    std::cout << out.dump() << "\n";
  } else {
    std::cout << "scenario " << scenario->name << ", model " << o.model << ", actuators "
              << o.actuators << ", J against the "
              << (o.fitness_reference == "desired" ? "desired trajectory" : "reference model")
              << "\n"
              << FormatSimResult(*result);
  }
  return absl::OkStatus();
}

}  // namespace

Command AddSimulateCommand(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "simulate", "Simulate MRAC gains from a gains file on a scenario; print J and diagnostics");
  auto o = std::make_shared<SimulateOptions>();
  sub->add_option("--gains", o->gains, "Gains file (JSON with named genes)")->required();
  sub->add_option("--scenario", o->scenario, "step, sinusoid, disturbance or custom")
      ->capture_default_str();
  sub->add_option("--model", o->model, "Robot model: " + absl::StrJoin(robot::ModelNames(), ", "))
      ->capture_default_str();
  sub->add_option("--actuators", o->actuators, "Actuator limits: unlimited, table4 or per-joint")
      ->capture_default_str();
  sub->add_option("--tau-limit", o->tau_limit,
                  "Per-joint torque limits for --actuators per-joint, 6 values, N·m");
  sub->add_option("--trace", o->trace, "Write the trace (every step) to this CSV file");
  sub->add_option("--fitness-reference", o->fitness_reference,
                  "Measure J against the reference model xm (model) or the desired θd (desired)")
      ->check(CLI::IsMember({"model", "desired"}))
      ->capture_default_str();
  sub->add_option("--trajectory", o->trajectory,
                  "For --scenario custom: CSV of the desired trajectory, header then t,q1..q6 "
                  "(s, rad)");
  sub->add_option("--duration", o->duration,
                  "For --scenario custom: simulated time, s (default: the last sample's time)");
  sub->add_flag("--json", o->json, "Print one JSON object");
  return {sub, [o, sub]() { return RunSimulate(*o, *sub); }};
}

}  // namespace pumatune::cli
