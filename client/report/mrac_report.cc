#include "client/report/mrac_report.h"

#include <map>
#include <set>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "client/output/fitness_text.h"
#include "client/output/text_table.h"
#include "client/report/scenario_metrics.h"
#include "client/rpc/best_gains.h"
#include "worker/problems/tuning_from_proto.h"

namespace pumatune::cli::report {
namespace {

constexpr char kCoordinator[] = "re-simulated on the coordinator (TraceGenome)";
constexpr char kInProcess[] = "re-simulated in process (--local)";
constexpr char kNotTheJobs[] =
    "re-simulated in process: TraceGenome runs only the job's own scenarios";
constexpr char kTooLong[] =
    "re-simulated in process: its every sample would not fit in one TraceGenome reply";
constexpr char kSameName[] =
    "re-simulated in process: TraceGenome finds a scenario by its name, and an earlier one of "
    "the job's has this name";

// The paper's scenarios (SPEC 3), each simulated with the job's best gains whatever the job was
// tuned on.
struct PaperRun {
  const char* id;
  const char* scenario;
  sim::ActuatorMode mode;
};
constexpr PaperRun kStep{"step_unlimited", "step", sim::ActuatorMode::kUnlimited};
constexpr PaperRun kStepTable4{"step_table4", "step", sim::ActuatorMode::kTable4};
constexpr PaperRun kSinusoid{"sinusoid_unlimited", "sinusoid", sim::ActuatorMode::kUnlimited};
constexpr PaperRun kDisturbance{"disturbance_unlimited", "disturbance",
                                sim::ActuatorMode::kUnlimited};
constexpr PaperRun kPaperRuns[] = {kStep, kStepTable4, kSinusoid, kDisturbance};

// The zooms: the first 0.5 s, where the torques act, and the load of the disturbance (2.6–2.7 s)
// with the recovery after it.
constexpr std::pair<double, double> kStart{0, 0.5};
constexpr std::pair<double, double> kLoad{2.5, 3.7};

std::string Label(const sim::Scenario& s) {
  return absl::StrFormat("%s, %s actuators, %g s", s.name, sim::ActuatorModeName(s.actuators.mode),
                         s.duration);
}

// The paper run that a job's scenario is, if any: the same built-in scenario, actuators,
// duration and step.
const PaperRun* PaperRunOf(const sim::Scenario& s, double g) {
  for (const PaperRun& paper : kPaperRuns) {
    const absl::StatusOr<sim::Scenario> builtin = sim::BuiltinScenario(paper.scenario, g);
    if (s.name == paper.scenario && s.actuators.mode == paper.mode &&
        s.duration == builtin->duration && s.dt == builtin->dt) {
      return &paper;
    }
  }
  return nullptr;
}

// When the last load of a disturbed scenario ends, s.
double LoadEnd(const sim::Scenario& scenario) {
  double end = 0;
  for (const sim::Disturbance& d : scenario.disturbances) end = std::max(end, d.t_end);
  return end;
}

// max |τcmd| / τmax of one joint: shown for every run, unlimited actuators included.
std::string TorqueRatio(const Run& run, int joint) {
  return run.tau_max[joint] > 0
             ? FormatNumber(run.trace.diagnostics.max_tau[joint] / run.tau_max[joint])
             : "-";
}

// The diagnostics that mean something for each kind of run (scenario_metrics.h), one row per
// joint: settling, overshoot and final error for a step; RMS and max ε and the lag for a tracking
// run; the deviation from the undisturbed run and the recovery for a disturbed one.
std::vector<Table> DiagnosticsTables(const std::vector<Run>& runs,
                                     const std::map<std::string, Trace>& undisturbed) {
  Table step{"Step runs: diagnostics per joint (SPEC 4)",
             {"run", "joint", "settling (s)", "overshoot (%)", "final |ε| (rad)",
              "max |τcmd| / τmax", "saturated (%)"},
             {}};
  Table tracking{"Tracking runs: the tracking error ε = θd − q per joint",
                 {"run", "joint", "RMS ε (rad)", "max |ε| (rad)", "lag (ms)", "phase lag (°)",
                  "max |τcmd| / τmax"},
                 {}};
  Table disturbance{
      "Disturbance runs: the load's effect per joint, against the same run "
      "without it",
      {"run", "joint", "peak deviation (rad)", "recovery (s)", "max |τcmd| / τmax"},
      {}};
  for (const Run& run : runs) {
    const sim::Diagnostics& d = run.trace.diagnostics;
    switch (KindOf(run.scenario, run.trace)) {
      case RunKind::kStep:
        for (int j = 0; j < robot::kDof; ++j) {
          step.rows.push_back({run.id, std::to_string(j + 1), FormatNumber(d.settling_time[j]),
                               FormatNumber(d.overshoot[j]), FormatNumber(d.final_error[j]),
                               TorqueRatio(run, j), FormatNumber(100 * d.saturation_fraction[j])});
        }
        break;
      case RunKind::kTracking: {
        const TrackingMetrics m = Tracking(run.trace);
        for (int j = 0; j < robot::kDof; ++j) {
          tracking.rows.push_back(
              {run.id, std::to_string(j + 1), FormatNumber(m.rms_eps[j]),
               FormatNumber(m.max_eps[j]), FormatNumber(1e3 * m.lag[j]),
               m.frequency[j] > 0 ? FormatNumber(360 * m.frequency[j] * m.lag[j]) : "-",
               TorqueRatio(run, j)});
        }
        break;
      }
      case RunKind::kDisturbance: {
        const auto twin = undisturbed.find(run.id);
        if (twin == undisturbed.end()) break;
        const DisturbanceMetrics m = Disturbance(run.trace, twin->second, LoadEnd(run.scenario));
        for (int j = 0; j < robot::kDof; ++j) {
          disturbance.rows.push_back(
              {run.id, std::to_string(j + 1), FormatNumber(m.peak_deviation[j]),
               m.recovered[j] ? FormatNumber(m.recovery[j]) : "not within 5 % by the end",
               TorqueRatio(run, j)});
        }
        break;
      }
    }
  }
  std::vector<Table> tables;
  for (Table* t : {&step, &tracking, &disturbance}) {
    if (!t->rows.empty()) tables.push_back(std::move(*t));
  }
  return tables;
}

// diagnostics.dat: the numbers of the diagnostics table, run by run (numbered as in its comment).
std::string DiagnosticsDat(const std::vector<const Run*>& runs) {
  std::vector<std::string> comment = {"Diagnostics per run and joint (SPEC 4); runs:"};
  std::vector<std::vector<double>> rows;
  for (size_t r = 0; r < runs.size(); ++r) {
    const Run& run = *runs[r];
    comment.push_back(absl::StrCat(r + 1, ": ", run.id, " (", run.label, ")"));
    const sim::Diagnostics& d = run.trace.diagnostics;
    for (int i = 0; i < robot::kDof; ++i) {
      rows.push_back({static_cast<double>(r + 1), static_cast<double>(i + 1), d.settling_time[i],
                      d.overshoot[i], d.rms_error[i], d.max_error[i], d.max_tau[i],
                      d.saturation_fraction[i], run.trace.J, d.diverged ? 1.0 : 0.0});
    }
  }
  return DatTable(comment,
                  {"run", "joint", "settling_time_s", "overshoot_percent", "rms_error_rad",
                   "max_error_rad", "max_tau_Nm", "saturation_fraction", "J", "diverged"},
                  rows);
}

}  // namespace

absl::StatusOr<MracReport> WriteMracData(const CoordinatorClient& client, const MracJob& in,
                                         bool local, const std::string& dir) {
  const int64_t id = in.job.id();
  absl::StatusOr<problems::Tuning> mrac = problems::TuningFromProto(in.job.spec().mrac());
  if (!mrac.ok()) return mrac.status();
  const absl::StatusOr<BestGains> best = BestGainsOf(id, in.best);
  if (!best.ok()) return best.status();
  const std::vector<double> genome(in.best.gains().begin(), in.best.gains().end());
  const sim::SimOptions& options = mrac->problem.options;
  const sim::FitnessReference reference = options.fitness_reference;
  const double g = mrac->model.gravity().norm();

  // The job's own scenarios, then the paper's that are not among them.
  std::vector<Run> runs;
  std::vector<std::string> tuned_on;
  std::set<std::string> names, ids;
  double weighted_J = 0;
  for (size_t k = 0; k < mrac->problem.scenarios.size(); ++k) {
    const sim::WeightedScenario& ws = mrac->problem.scenarios[k];
    Run run;
    run.scenario = ws.scenario;
    run.label = Label(ws.scenario);
    tuned_on.push_back(absl::StrFormat("%s (weight %g)", run.label, ws.weight));
    const PaperRun* paper = PaperRunOf(ws.scenario, g);
    run.id = paper != nullptr && !ids.contains(paper->id)
                 ? paper->id
                 : absl::StrCat("scenario", k + 1, "_", ws.scenario.name, "_",
                                sim::ActuatorModeName(ws.scenario.actuators.mode));
    const bool first_of_name = names.insert(ws.scenario.name).second;
    const bool fits = FitsOneReply(ws.scenario);
    absl::StatusOr<Trace> trace =
        local || !first_of_name || !fits
            ? SimulateLocally(mrac->plants[0], ws.scenario, best->gains, options)
            : TraceOnCoordinator(client, id, genome, ws.scenario.name,
                                 static_cast<int>(k) * sim::VariantCount(mrac->problem),
                                 in.best.best());
    if (!trace.ok()) return trace.status();
    run.source = local ? kInProcess : !first_of_name ? kSameName : !fits ? kTooLong : kCoordinator;
    run.trace = *std::move(trace);
    run.tau_max = mrac->model.tau_max();
    weighted_J += ws.weight * run.trace.J;
    ids.insert(run.id);
    runs.push_back(std::move(run));
  }
  const size_t job_runs = runs.size();
  for (const PaperRun& paper : kPaperRuns) {
    if (ids.contains(paper.id)) continue;
    Run run;
    run.id = paper.id;
    run.scenario = *sim::BuiltinScenario(paper.scenario, g);
    run.scenario.actuators.mode = paper.mode;
    run.label = Label(run.scenario);
    absl::StatusOr<Trace> trace = SimulateLocally(mrac->model, run.scenario, best->gains, options);
    if (!trace.ok()) return trace.status();
    run.source = local ? kInProcess : kNotTheJobs;
    run.trace = *std::move(trace);
    run.tau_max = mrac->model.tau_max();
    ids.insert(run.id);
    runs.push_back(std::move(run));
  }
  const auto find = [&runs](const char* run_id) -> const Run& {
    for (const Run& run : runs) {
      if (run.id == run_id) return run;
    }
    return runs.front();  // unreachable: every paper run was added above
  };

  // Each disturbed run again without its load, for the deviation the load causes.
  std::map<std::string, Trace> undisturbed;
  for (size_t k = 0; k < runs.size(); ++k) {
    if (runs[k].scenario.disturbances.empty()) continue;
    sim::Scenario without = runs[k].scenario;
    without.disturbances.clear();
    absl::StatusOr<Trace> trace = SimulateLocally(k < job_runs ? mrac->plants[0] : mrac->model,
                                                  without, best->gains, options);
    if (!trace.ok()) return trace.status();
    undisturbed.emplace(runs[k].id, *std::move(trace));
  }

  for (Run& run : runs) {
    if (run.trace.cut) {
      absl::StrAppend(&run.label, " (drawn for its first ", kMaxLocalRows,
                      " samples; the diagnostics cover the whole run)");
    }
  }

  MracReport report;
  report.tuned_on = absl::StrJoin(tuned_on, "; ");
  for (const Run& run : runs) {
    if (absl::Status s = WriteTextFile(dir, run.dat(), RunDat(run, reference)); !s.ok()) return s;
  }
  if (absl::Status s = WriteTextFile(dir, "fig04_fitness.dat", FitnessDat(in.generations));
      !s.ok()) {
    return s;
  }

  report.sections.push_back(
      {"Fitness per generation (Fig. 4)",
       absl::StrFormat("The best individual: fitness %s (generation %d, island %d). Its gains "
                       "re-simulated on the job's scenarios give Σ weight·J = %s.",
                       FormatFitness(in.best.best().fitness(), /*encoded=*/true),
                       in.best.best().generation(), in.best.best().island(),
                       FormatNumber(weighted_J)),
       {FitnessPlot(in.generations)}});
  const Run& step = find(kStep.id);
  const Run& table4 = find(kStepTable4.id);
  report.sections.push_back(
      {"Step response (Figs. 5–10)",
       "The step of SPEC 3 (θd jumps at t = 0 to (0.8, −0.5, 0.6, 0.5, 0.5, 0.5) rad). Figs. 5–8 "
       "with unlimited actuators (the paper's \"more powerful actuators\"), Figs. 9–10 with the "
       "torques saturated at Table 4's maxima.",
       {ErrorPlot(step, "Fig. 5", 0), ModelErrorPlot(step, "Fig. 5", 0, reference),
        ErrorPlot(step, "Fig. 6", 3), ModelErrorPlot(step, "Fig. 6", 3, reference),
        TorquePlot(step, "Fig. 7", 0), TorquePlot(step, "Fig. 7", 0, kStart),
        TorquePlot(step, "Fig. 8", 3), TorquePlot(step, "Fig. 8", 3, kStart),
        TorquePlot(table4, "Fig. 9", 0), TorquePlot(table4, "Fig. 9", 0, kStart),
        TorquePlot(table4, "Fig. 10", 3), TorquePlot(table4, "Fig. 10", 3, kStart)}});
  const Run& sinusoid = find(kSinusoid.id);
  report.sections.push_back(
      {"Sinusoid tracking (Figs. 11–15)",
       "θd(t) = q(0) + 0.5 rad · sin(2π · 0.5 Hz · t) on every joint, unlimited actuators.",
       {DesiredPlot(sinusoid, "Fig. 11"), ErrorPlot(sinusoid, "Fig. 12", 0),
        ModelErrorPlot(sinusoid, "Fig. 12", 0, reference), ErrorPlot(sinusoid, "Fig. 13", 3),
        ModelErrorPlot(sinusoid, "Fig. 13", 3, reference), TorquePlot(sinusoid, "Fig. 14", 0),
        TorquePlot(sinusoid, "Fig. 14", 0, kStart), TorquePlot(sinusoid, "Fig. 15", 3),
        TorquePlot(sinusoid, "Fig. 15", 3, kStart)}});
  const Run& disturbance = find(kDisturbance.id);
  report.sections.push_back(
      {"Disturbance rejection (Figs. 16–19)",
       "The step, plus a downward force of 10 kg · g on the flange during 2.6 s ≤ t < 2.7 s, "
       "unlimited actuators.",
       {ResponsePlot(disturbance, "Figs. 16–19"), ErrorPlot(disturbance, "Fig. 16", 0),
        ErrorPlot(disturbance, "Fig. 16", 0, kLoad),
        ModelErrorPlot(disturbance, "Fig. 16", 0, reference), ErrorPlot(disturbance, "Fig. 17", 3),
        ErrorPlot(disturbance, "Fig. 17", 3, kLoad),
        ModelErrorPlot(disturbance, "Fig. 17", 3, reference), TorquePlot(disturbance, "Fig. 18", 0),
        TorquePlot(disturbance, "Fig. 18", 0, kLoad), TorquePlot(disturbance, "Fig. 19", 3),
        TorquePlot(disturbance, "Fig. 19", 3, kLoad)}});
  for (size_t k = 0; k < job_runs; ++k) {
    const Run& run = runs[k];
    if (!absl::StartsWith(run.id, "scenario")) continue;  // drawn as a paper figure
    const std::string figure = absl::StrCat("Job scenario ", k + 1);
    report.sections.push_back(
        {absl::StrCat("The job's scenario ", k + 1, ": ", run.label),
         "One of the scenarios the job was tuned on that is none of the paper's; drawn as "
         "Figs. 5–8.",
         {ErrorPlot(run, figure, 0), ModelErrorPlot(run, figure, 0, reference),
          ErrorPlot(run, figure, 3), ModelErrorPlot(run, figure, 3, reference),
          TorquePlot(run, figure, 0), TorquePlot(run, figure, 3)}});
  }

  Table run_table{"Re-simulations of the best gains",
                  {"run", "scenario", "J (rad·√s)", "stopped early", "how"},
                  {}};
  std::vector<const Run*> all;
  for (const Run& run : runs) {
    const sim::Diagnostics& d = run.trace.diagnostics;
    run_table.rows.push_back({run.id, run.label, FormatNumber(run.trace.J),
                              d.diverged || d.stiff ? StopText(d) : "no", run.source});
    all.push_back(&run);
  }
  report.tables = {run_table};
  for (Table& t : DiagnosticsTables(runs, undisturbed)) report.tables.push_back(std::move(t));
  if (absl::Status s = WriteTextFile(dir, "diagnostics.dat", DiagnosticsDat(all)); !s.ok()) {
    return s;
  }
  return report;
}

}  // namespace pumatune::cli::report
