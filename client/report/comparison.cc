#include "client/report/comparison.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "client/output/fitness_text.h"
#include "client/output/text_table.h"
#include "client/report/mrac_figures.h"
#include "client/report/resimulation.h"
#include "client/rpc/best_gains.h"
#include "worker/problems/tuning_from_proto.h"

namespace pumatune::cli::report {
namespace {

// The paper's scenarios compared, all with unlimited actuators (SPEC 3).
constexpr const char* kScenarios[] = {"step", "sinusoid", "disturbance"};

std::string Label(const v1::Job& job) {
  return job.spec().name().empty() ? absl::StrCat("job ", job.id())
                                   : absl::StrCat("job ", job.id(), " (", job.spec().name(), ")");
}

std::string FitnessDatName(int64_t id) { return absl::StrCat("job", id, "_fitness.dat"); }
std::string RunDatName(int64_t id, const std::string& scenario) {
  return absl::StrCat("job", id, "_", scenario, "_unlimited.dat");
}

// The best fitness over the islands after each generation.
std::string BestPerGeneration(const ComparedJob& c) {
  std::vector<std::vector<double>> rows;
  for (const v1::GenerationRecord& g : c.generations.generations()) {
    double best = std::numeric_limits<double>::infinity();
    for (const v1::IslandStats& island : g.islands()) best = std::min(best, island.best());
    rows.push_back({static_cast<double>(g.generation()), best});
  }
  return DatTable(
      {absl::StrCat(Label(c.job), ": the best fitness over its islands per generation")},
      {"generation", "best"}, rows);
}

// ‖ε‖ = sqrt(Σ_j (θd_j − q_j)²) from RunDat's eps columns (20–25).
constexpr char kEpsNorm[] = "1:(sqrt($20**2 + $21**2 + $22**2 + $23**2 + $24**2 + $25**2))";

}  // namespace

absl::Status AddComparison(const std::vector<ComparedJob>& jobs, const std::string& dir,
                           Page& page) {
  Plot fitness;
  fitness.name = "compare_fitness";
  fitness.title = "Best fitness per generation";
  fitness.caption =
      "The best fitness over each job's islands after each generation (generation 0 is the "
      "initial population); each job's own objective, on a logarithmic scale.";
  fitness.xlabel = "generation";
  fitness.ylabel = "best fitness";
  fitness.log_y = true;
  std::vector<Plot> responses;
  for (const char* scenario : kScenarios) {
    Plot& plot = responses.emplace_back();
    plot.name = absl::StrCat("compare_", scenario);
    plot.title =
        absl::StrCat("Tracking error norm ‖ε‖ = ‖θd − q‖ (", scenario, ", unlimited actuators)");
    plot.caption = absl::StrCat(
        "Each job's best gains on the paper's ", scenario,
        " scenario: the Euclidean norm over the six joints of the tracking error ε = θd − q "
        "(paper eq. 10), logarithmic scale.");
    plot.xlabel = "time t (s)";
    plot.ylabel = "‖θd − q‖ (rad)";
    plot.log_y = true;
  }
  Table compared{"The jobs compared", {"job", "state", "seed", "best fitness", "generations"}, {}};
  Table js{
      "J of each job's best gains on the paper's scenarios (unlimited actuators)",
      {"job", "J measures", "step J", "sinusoid J", "disturbance J", "max |τcmd| / τmax (step)"},
      {}};

  for (size_t k = 0; k < jobs.size(); ++k) {
    const ComparedJob& c = jobs[k];
    const int64_t id = c.job.id();
    absl::StatusOr<problems::Tuning> mrac = problems::TuningFromProto(c.job.spec().mrac());
    if (!mrac.ok()) return mrac.status();
    const absl::StatusOr<BestGains> best = BestGainsOf(id, c.best);
    if (!best.ok()) return best.status();
    if (absl::Status s = WriteTextFile(dir, FitnessDatName(id), BestPerGeneration(c)); !s.ok()) {
      return s;
    }
    const std::string color = absl::StrCat(" lc ", k + 1);
    fitness.series.push_back(
        {FitnessDatName(id), "1:2", Label(c.job), "linespoints lw 2 pt 7 ps 0.5" + color});
    std::vector<std::string> row = {
        Label(c.job), mrac->problem.options.fitness_reference == sim::FitnessReference::kDesired
                          ? "θd − q"
                          : "xm − q"};
    double step_ratio = 0;
    for (size_t s = 0; s < std::size(kScenarios); ++s) {
      Run run;
      run.id = absl::StrCat("job", id, "_", kScenarios[s], "_unlimited");
      run.label = absl::StrCat(Label(c.job), ": ", kScenarios[s], ", unlimited actuators");
      run.source = "re-simulated in process";
      run.scenario = *sim::BuiltinScenario(kScenarios[s], mrac->model.gravity().norm());
      run.tau_max = mrac->model.tau_max();
      absl::StatusOr<Trace> trace =
          SimulateLocally(mrac->model, run.scenario, best->gains, mrac->problem.options);
      if (!trace.ok()) return trace.status();
      run.trace = *std::move(trace);
      if (absl::Status w = WriteTextFile(dir, RunDatName(id, kScenarios[s]),
                                         RunDat(run, mrac->problem.options.fitness_reference));
          !w.ok()) {
        return w;
      }
      responses[s].series.push_back(
          {RunDatName(id, kScenarios[s]), kEpsNorm, Label(c.job), "lines lw 1.5" + color});
      const sim::Diagnostics& d = run.trace.diagnostics;
      row.push_back(d.diverged || d.stiff
                        ? absl::StrCat(FormatNumber(run.trace.J), " (", StopText(d), ")")
                        : FormatNumber(run.trace.J));
      if (s == 0) {
        for (int j = 0; j < robot::kDof; ++j) {
          if (run.tau_max[j] > 0) step_ratio = std::max(step_ratio, d.max_tau[j] / run.tau_max[j]);
        }
      }
    }
    row.push_back(FormatNumber(step_ratio));
    js.rows.push_back(std::move(row));
    compared.rows.push_back(
        {Label(c.job), v1::JobState_Name(c.job.state()), std::to_string(c.job.spec().seed()),
         FormatFitness(c.best.best().fitness(), /*encoded=*/true),
         c.job.has_generation() ? std::to_string(c.job.generation() + 1) : "0"});
  }
  page.sections.push_back(
      {"Fitness per generation", "Each job's own fitness (Fig. 4 of each).", {fitness}});
  page.sections.push_back(
      {"The best gains on the paper's scenarios",
       "Every job's best gains re-simulated in process on the step, sinusoid and disturbance of "
       "SPEC 3, whatever each was tuned on.",
       responses});
  page.tables = {compared, js};
  return absl::OkStatus();
}

}  // namespace pumatune::cli::report
