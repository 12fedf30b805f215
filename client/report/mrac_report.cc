#include "client/report/mrac_report.h"

#include <algorithm>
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

// What every re-simulation of one report shares.
struct Resim {
  const CoordinatorClient& client;
  const MracJob& in;
  const problems::Tuning& mrac;
  const BestGains& best;
  bool local;
};

// The job's own scenarios, re-simulated, with what the report says of them.
struct JobRuns {
  std::vector<Run> runs;
  std::vector<std::string> tuned_on;  // each scenario's label and weight
  double weighted_J = 0;              // Σ weight·J over the job's scenarios
};

absl::StatusOr<JobRuns> RunJobScenarios(const Resim& r) {
  const int64_t id = r.in.job.id();
  const std::vector<double> genome(r.in.best.gains().begin(), r.in.best.gains().end());
  const sim::SimOptions& options = r.mrac.problem.options;
  const double g = r.mrac.model.gravity().norm();
  JobRuns out;
  std::set<std::string> names, ids;
  for (size_t k = 0; k < r.mrac.problem.scenarios.size(); ++k) {
    const sim::WeightedScenario& ws = r.mrac.problem.scenarios[k];
    Run run;
    run.scenario = ws.scenario;
    run.label = Label(ws.scenario);
    out.tuned_on.push_back(absl::StrFormat("%s (weight %g)", run.label, ws.weight));
    const PaperRun* paper = PaperRunOf(ws.scenario, g);
    run.id = paper != nullptr && !ids.contains(paper->id)
                 ? paper->id
                 : absl::StrCat("scenario", k + 1, "_", ws.scenario.name, "_",
                                sim::ActuatorModeName(ws.scenario.actuators.mode));
    const bool first_of_name = names.insert(ws.scenario.name).second;
    const bool fits = FitsOneReply(ws.scenario);
    absl::StatusOr<Trace> trace =
        r.local || !first_of_name || !fits
            ? SimulateLocally(r.mrac.plants[0], ws.scenario, r.best.gains, options)
            : TraceOnCoordinator(r.client, id, genome, ws.scenario.name,
                                 static_cast<int>(k) * sim::VariantCount(r.mrac.problem),
                                 r.in.best.best());
    if (!trace.ok()) return trace.status();
    run.source = r.local          ? kInProcess
                 : !first_of_name ? kSameName
                 : !fits          ? kTooLong
                                  : kCoordinator;
    run.trace = *std::move(trace);
    run.tau_max = r.mrac.model.tau_max();
    out.weighted_J += ws.weight * run.trace.J;
    ids.insert(run.id);
    out.runs.push_back(std::move(run));
  }
  return out;
}

// The paper's runs that are not among the job's, re-simulated in process on the nominal model.
absl::Status AddPaperRuns(const Resim& r, std::vector<Run>& runs) {
  const double g = r.mrac.model.gravity().norm();
  for (const PaperRun& paper : kPaperRuns) {
    if (std::any_of(runs.begin(), runs.end(), [&](const Run& run) { return run.id == paper.id; })) {
      continue;
    }
    Run run;
    run.id = paper.id;
    run.scenario = *sim::BuiltinScenario(paper.scenario, g);
    run.scenario.actuators.mode = paper.mode;
    run.label = Label(run.scenario);
    absl::StatusOr<Trace> trace =
        SimulateLocally(r.mrac.model, run.scenario, r.best.gains, r.mrac.problem.options);
    if (!trace.ok()) return trace.status();
    run.source = r.local ? kInProcess : kNotTheJobs;
    run.trace = *std::move(trace);
    run.tau_max = r.mrac.model.tau_max();
    runs.push_back(std::move(run));
  }
  return absl::OkStatus();
}

// Each disturbed run again without its load, for the deviation the load causes: on the job's
// first plant for the first `job_runs` runs, else on the nominal model.
absl::StatusOr<std::map<std::string, Trace>> Undisturbed(const Resim& r,
                                                         const std::vector<Run>& runs,
                                                         size_t job_runs) {
  std::map<std::string, Trace> undisturbed;
  for (size_t k = 0; k < runs.size(); ++k) {
    if (runs[k].scenario.disturbances.empty()) continue;
    sim::Scenario without = runs[k].scenario;
    without.disturbances.clear();
    absl::StatusOr<Trace> trace = SimulateLocally(k < job_runs ? r.mrac.plants[0] : r.mrac.model,
                                                  without, r.best.gains, r.mrac.problem.options);
    if (!trace.ok()) return trace.status();
    undisturbed.emplace(runs[k].id, *std::move(trace));
  }
  return undisturbed;
}

const Run& Find(const std::vector<Run>& runs, const char* run_id) {
  for (const Run& run : runs) {
    if (run.id == run_id) return run;
  }
  return runs.front();  // unreachable: AddPaperRuns added every paper run
}

// The sections of the paper's Figs. 5–19: its step, sinusoid and disturbance runs.
std::vector<Section> PaperSections(const std::vector<Run>& runs, sim::FitnessReference reference) {
  std::vector<Section> sections;
  const Run& step = Find(runs, kStep.id);
  const Run& table4 = Find(runs, kStepTable4.id);
  sections.push_back(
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
  const Run& sinusoid = Find(runs, kSinusoid.id);
  sections.push_back(
      {"Sinusoid tracking (Figs. 11–15)",
       "θd(t) = q(0) + 0.5 rad · sin(2π · 0.5 Hz · t) on every joint, unlimited actuators.",
       {DesiredPlot(sinusoid, "Fig. 11"), ErrorPlot(sinusoid, "Fig. 12", 0),
        ModelErrorPlot(sinusoid, "Fig. 12", 0, reference), ErrorPlot(sinusoid, "Fig. 13", 3),
        ModelErrorPlot(sinusoid, "Fig. 13", 3, reference), TorquePlot(sinusoid, "Fig. 14", 0),
        TorquePlot(sinusoid, "Fig. 14", 0, kStart), TorquePlot(sinusoid, "Fig. 15", 3),
        TorquePlot(sinusoid, "Fig. 15", 3, kStart)}});
  const Run& disturbance = Find(runs, kDisturbance.id);
  sections.push_back(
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
  return sections;
}

// A section for each of the first `job_runs` runs that is none of the paper's, drawn as
// Figs. 5–8.
std::vector<Section> JobScenarioSections(const std::vector<Run>& runs, size_t job_runs,
                                         sim::FitnessReference reference) {
  std::vector<Section> sections;
  for (size_t k = 0; k < job_runs; ++k) {
    const Run& run = runs[k];
    if (!absl::StartsWith(run.id, "scenario")) continue;  // drawn as a paper figure
    const std::string figure = absl::StrCat("Job scenario ", k + 1);
    sections.push_back(
        {absl::StrCat("The job's scenario ", k + 1, ": ", run.label),
         "One of the scenarios the job was tuned on that is none of the paper's; drawn as "
         "Figs. 5–8.",
         {ErrorPlot(run, figure, 0), ModelErrorPlot(run, figure, 0, reference),
          ErrorPlot(run, figure, 3), ModelErrorPlot(run, figure, 3, reference),
          TorquePlot(run, figure, 0), TorquePlot(run, figure, 3)}});
  }
  return sections;
}

Table RunTable(const std::vector<Run>& runs) {
  Table table{"Re-simulations of the best gains",
              {"run", "scenario", "J (rad·√s)", "stopped early", "how"},
              {}};
  for (const Run& run : runs) {
    const sim::Diagnostics& d = run.trace.diagnostics;
    table.rows.push_back({run.id, run.label, FormatNumber(run.trace.J),
                          d.diverged || d.stiff ? StopText(d) : "no", run.source});
  }
  return table;
}

}  // namespace

absl::StatusOr<MracReport> WriteMracData(const CoordinatorClient& client, const MracJob& in,
                                         bool local, const std::string& dir) {
  absl::StatusOr<problems::Tuning> mrac = problems::TuningFromProto(in.job.spec().mrac());
  if (!mrac.ok()) return mrac.status();
  const absl::StatusOr<BestGains> best = BestGainsOf(in.job.id(), in.best);
  if (!best.ok()) return best.status();
  const Resim r{client, in, *mrac, *best, local};
  const sim::FitnessReference reference = mrac->problem.options.fitness_reference;

  absl::StatusOr<JobRuns> job = RunJobScenarios(r);
  if (!job.ok()) return job.status();
  std::vector<Run>& runs = job->runs;
  const size_t job_runs = runs.size();
  if (absl::Status s = AddPaperRuns(r, runs); !s.ok()) return s;
  const absl::StatusOr<std::map<std::string, Trace>> undisturbed = Undisturbed(r, runs, job_runs);
  if (!undisturbed.ok()) return undisturbed.status();
  for (Run& run : runs) {
    if (run.trace.cut) {
      absl::StrAppend(&run.label, " (drawn for its first ", kMaxLocalRows,
                      " samples; the diagnostics cover the whole run)");
    }
  }

  for (const Run& run : runs) {
    if (absl::Status s = WriteTextFile(dir, run.dat(), RunDat(run, reference)); !s.ok()) return s;
  }
  if (absl::Status s = WriteTextFile(dir, "fig04_fitness.dat", FitnessDat(in.generations));
      !s.ok()) {
    return s;
  }
  std::vector<const Run*> all;
  for (const Run& run : runs) all.push_back(&run);
  if (absl::Status s = WriteTextFile(dir, "diagnostics.dat", DiagnosticsDat(all)); !s.ok()) {
    return s;
  }

  MracReport report;
  report.tuned_on = absl::StrJoin(job->tuned_on, "; ");
  report.sections.push_back(
      {"Fitness per generation (Fig. 4)",
       absl::StrFormat("The best individual: fitness %s (generation %d, island %d). Its gains "
                       "re-simulated on the job's scenarios give Σ weight·J = %s.",
                       FormatFitness(in.best.best().fitness(), /*encoded=*/true),
                       in.best.best().generation(), in.best.best().island(),
                       FormatNumber(job->weighted_J)),
       {FitnessPlot(in.generations)}});
  for (Section& s : PaperSections(runs, reference)) report.sections.push_back(std::move(s));
  for (Section& s : JobScenarioSections(runs, job_runs, reference)) {
    report.sections.push_back(std::move(s));
  }
  report.tables = {RunTable(runs)};
  for (Table& t : DiagnosticsTables(runs, *undisturbed)) report.tables.push_back(std::move(t));
  return report;
}

}  // namespace pumatune::cli::report
