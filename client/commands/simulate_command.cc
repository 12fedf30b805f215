// `pumatune simulate`: runs MRAC gains from a gains file on a scenario, locally (SPEC 2–4, 8), and
// prints the fitness J and the diagnostics; optionally writes the trace as CSV.
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_replace.h"
#include "absl/strings/strip.h"
#include "client/args/vector_arg.h"
#include "client/commands/registry.h"
#include "client/files/gains_file.h"
#include "client/files/trajectory_file.h"
#include "client/output/diagnostics_output.h"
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
  std::string steps;
  double duration = 0;
  std::string solver = "dopri5";
  double rtol = sim::kDefaultRtol;
  double atol = sim::kDefaultAtol;
  double dt = 1e-3;
  double max_step = 0;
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
    absl::StatusOr<sim::Scenario> builtin =
        sim::BuiltinScenario(o.scenario, model.gravity().norm());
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

  absl::StatusOr<sim::SolverKind> solver = sim::ParseSolverKind(o.solver);
  if (!solver.ok())
    return absl::InvalidArgumentError(absl::StrCat("--", solver.status().message()));
  if (*solver == sim::SolverKind::kRk4) {
    for (const char* flag : {"--rtol", "--atol", "--max-step"}) {
      if (app.count(flag) > 0) {
        return absl::InvalidArgumentError(absl::StrCat(flag, ": for --solver dopri5 only"));
      }
    }
  }
  scenario.solver = {*solver, o.rtol, o.atol, o.max_step};
  scenario.dt = o.dt;
  if (absl::Status status = sim::ValidateScenario(scenario); !status.ok()) {
    // "scenario.rtol: ..." names the flag --rtol.
    absl::string_view message = status.message();
    if (absl::ConsumePrefix(&message, "scenario.")) {
      return absl::InvalidArgumentError(
          absl::StrCat("--", absl::StrReplaceAll(message, {{"max_step:", "max-step:"}})));
    }
    return status;
  }
  return scenario;
}

// Writes each step the solver tried as a CSV line: t_s, h_s, error, accepted.
class StepCsvWriter final : public sim::TraceSink {
 public:
  StepCsvWriter(sim::TraceSink* rows, std::ofstream out) : rows_(rows), out_(std::move(out)) {
    out_ << "t_s,h_s,error,accepted\n";
  }
  void Record(const sim::TraceRow& row) override {
    if (rows_ != nullptr) rows_->Record(row);
  }
  void RecordStep(const sim::SolverStep& step) override {
    out_ << absl::StrFormat("%.17g,%.17g,%.6g,%d\n", step.t, step.h, step.error,
                            step.accepted ? 1 : 0);
  }
  bool ok() {
    out_.flush();
    return static_cast<bool>(out_);
  }

 private:
  sim::TraceSink* rows_;
  std::ofstream out_;
};

absl::Status RunSimulate(const SimulateOptions& o, const CLI::App& app) {
  const absl::StatusOr<control::MracGains> gains = ReadGainsFile(o.gains);
  if (!gains.ok()) return gains.status();
  const absl::StatusOr<control::AdaptationOptions> adaptation = ReadGainsAdaptation(o.gains);
  if (!adaptation.ok()) return adaptation.status();
  const absl::StatusOr<robot::Model> model = robot::MakeModel(o.model);
  if (!model.ok()) return model.status();
  const absl::StatusOr<sim::Scenario> scenario = MakeScenario(o, app, *model);
  if (!scenario.ok()) return scenario.status();

  sim::SimOptions options;
  options.adaptation = *adaptation;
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
  std::unique_ptr<StepCsvWriter> steps;
  if (!o.steps.empty()) {
    std::ofstream out(o.steps);
    if (!out)
      return absl::InvalidArgumentError(absl::StrCat("--steps: cannot write '", o.steps, "'"));
    steps = std::make_unique<StepCsvWriter>(trace.get(), std::move(out));
  }
  sim::TraceSink* sink = steps ? static_cast<sim::TraceSink*>(steps.get()) : trace.get();
  const absl::StatusOr<sim::SimResult> result =
      sim::Simulate(*model, *scenario, *gains, options, sink);
  if (!result.ok()) return result.status();
  if (trace) {
    if (absl::Status closed = trace->Close(); !closed.ok()) return closed;
  }
  if (steps && !steps->ok()) {
    return absl::InternalError(absl::StrCat("--steps: error writing '", o.steps, "'"));
  }
  const sim::SolverStats& stats = result->diagnostics.solver;
  const double min_step = std::isfinite(stats.min_step) ? stats.min_step : 0.0;

  if (o.json) {
    const nlohmann::ordered_json out = {
        {"J", result->J},
        {"solver", sim::SolverKindName(scenario->solver.kind)},
        {"rtol", scenario->solver.rtol},
        {"atol", scenario->solver.atol},
        {"dt_s", scenario->dt},
        {"steps_accepted", stats.steps_accepted},
        {"steps_rejected", stats.steps_rejected},
        {"min_step_s", min_step},
        {"saturation_edges", stats.saturation_edges},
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
              << FormatSimResult(*result)
              << (scenario->solver.kind == sim::SolverKind::kRk4
                      ? absl::StrFormat("solver: rk4, dt %g s: %d steps\n", scenario->dt,
                                        stats.steps_accepted)
                      : absl::StrFormat("solver: dopri5, rtol %g, atol %g: %d steps accepted, %d "
                                        "rejected, smallest %.3g s, %d saturation edges\n",
                                        scenario->solver.rtol, scenario->solver.atol,
                                        stats.steps_accepted, stats.steps_rejected, min_step,
                                        stats.saturation_edges));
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
  sub->add_option("--trace", o->trace,
                  "Write the trace (every sample period --dt) to this CSV file");
  sub->add_option("--steps", o->steps,
                  "Write every step the solver tried to this CSV file (t_s,h_s,error,accepted)");
  sub->add_option("--solver", o->solver,
                  "dopri5 (error-controlled Dormand-Prince 5(4)) or rk4 (fixed step --dt)")
      ->capture_default_str();
  sub->add_option("--rtol", o->rtol, "dopri5's relative tolerance")->capture_default_str();
  sub->add_option("--atol", o->atol, "dopri5's absolute tolerance of angles and rates (rad, rad/s)")
      ->capture_default_str();
  sub->add_option("--max-step", o->max_step, "dopri5's largest step, s (0: duration / 50)")
      ->capture_default_str();
  sub->add_option("--dt", o->dt, "RK4's step, and the sample period of diagnostics and traces, s")
      ->capture_default_str();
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
