// bench_presets: the paper and default presets side by side (issue "Tuning a control engineer
// would deploy"). Each preset's job runs in process for seeds 1..N (preset_run.h); its best is
// then simulated on the validation set (worker/sim/validation.h) and summarised per seed:
//   fitness and whether it meets the hard requirements; genes within 0.1 % of the box's width of
//   a bound (in search space); the validation rows that ask more than τmax, and that diverged or
//   went stiff; the 20 s sinusoids' growth (unlimited, Table 4); the largest recovery with the
//   2.5 kg payload; the median J vs xm over the Table 4 rows; the wall time.
// Then the medians over the seeds.
//   bench_presets [--seeds N] [--threads N] [--preset paper|default]   (both by default)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "CLI/CLI.hpp"
#include "absl/strings/str_cat.h"
#include "tests/bench/preset_run.h"
#include "worker/flags/flag_or_env.h"
#include "worker/problems/validation_runs.h"
#include "worker/sim/portable_libm.h"
#include "worker/sim/tuning.h"

namespace {

using namespace pumatune;

struct Figures {
  double fitness = 0;
  double feasible = 0;  // 1 or 0
  double genes_at_bound = 0;
  double rows_over_tau_max = 0;
  double rows_stopped = 0;
  double growth_unlimited = 0, growth_table4 = 0;
  double recovery_payload = 0;  // s
  double median_J_table4 = 0;
  double wall_time = 0;  // s
};

double Median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

double Worst(const google::protobuf::RepeatedField<double>& values) {
  return *std::max_element(values.begin(), values.end());
}

absl::StatusOr<Figures> Measure(const std::string& preset, uint64_t seed, int threads) {
  absl::StatusOr<bench::PresetRun> run = bench::RunPreset({preset, seed, {}, 0, threads}, {});
  if (!run.ok()) return run.status();
  Figures f;
  f.fitness = run->outcome.fitness;
  f.feasible = run->outcome.fitness < sim::kInfeasible ? 1 : 0;
  f.wall_time = run->wall_time;
  const ga::Problem& problem = run->problem;
  for (size_t g = 0; g < problem.genes().size(); ++g) {
    const double x = problem.Encode(static_cast<int>(g), run->outcome.genome[g]);
    const double width = problem.ub()[g] - problem.lb()[g];
    if (x - problem.lb()[g] <= 1e-3 * width || problem.ub()[g] - x <= 1e-3 * width) {
      f.genes_at_bound += 1;
    }
  }
  absl::StatusOr<v1::Validation> validation =
      problems::ValidateGenome(run->spec.mrac(), run->outcome.genome);
  if (!validation.ok()) return validation.status();
  std::vector<double> J_table4;
  for (const v1::ValidationRow& row : validation->rows()) {
    if (Worst(row.peak_torque()) > 1) f.rows_over_tau_max += 1;
    if (row.diverged() || row.stiff()) f.rows_stopped += 1;
    const bool table4 = row.actuators() == v1::ACTUATOR_MODE_TABLE4;
    if (row.growth() > 0) (table4 ? f.growth_table4 : f.growth_unlimited) = row.growth();
    if (row.variant().payload_kg() == 2.5) {
      f.recovery_payload = std::max(f.recovery_payload, row.recovery_s());
    }
    if (table4) J_table4.push_back(row.j());
  }
  f.median_J_table4 = Median(J_table4);
  return f;
}

void Print(const std::string& label, const Figures& f) {
  std::printf("%-16s %12.5g %8s %6.0f %10.0f %8.0f %9.3g %9.3g %11.3g %12.4g %8.1f\n",
              label.c_str(), f.fitness,
              f.feasible == 1   ? "yes"
              : f.feasible == 0 ? "no"
                                : "",
              f.genes_at_bound, f.rows_over_tau_max, f.rows_stopped, f.growth_unlimited,
              f.growth_table4, f.recovery_payload, f.median_J_table4, f.wall_time);
}

}  // namespace

int main(int argc, char** argv) {
  pumatune::sim::UsePortableLibm(argv);  // libm as on every other machine (portable_libm.h)
  int seeds = 5;
  int threads = std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::string> presets = {"paper", "default"};
  std::string only;
  CLI::App app(
      "The paper and default presets side by side: each preset's job in process for seeds "
      "1..N, its best simulated on the validation set and summarised, then the medians.",
      "bench_presets");
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.add_option("--seeds", seeds, "Seeds 1..N per preset")
      ->type_name("N")
      ->capture_default_str()
      ->transform(pumatune::flags::IntegerAtLeast(1));
  app.add_option("--threads", threads,
                 "Threads evaluating the GA's candidates [default: one per core]")
      ->type_name("N")
      ->transform(pumatune::flags::IntegerAtLeast(1));
  app.add_option("--preset", only, "Only this preset [default: both]")
      ->check(CLI::IsMember({"paper", "default"}));
  if (std::optional<int> exit_code = pumatune::flags::Parse(app, argc, argv)) return *exit_code;
  if (!only.empty()) presets = {only};
  std::printf("%-16s %12s %8s %6s %10s %8s %9s %9s %11s %12s %8s\n", "preset/seed", "fitness",
              "feasible", "bound", ">tau_max", "stopped", "growth_u", "growth_t4", "recovery_s",
              "J_t4_median", "wall_s");
  for (const std::string& preset : presets) {
    std::vector<Figures> all;
    for (int seed = 1; seed <= seeds; ++seed) {
      absl::StatusOr<Figures> f = Measure(preset, seed, threads);
      if (!f.ok()) {
        std::fprintf(stderr, "bench_presets: %s seed %d: %s\n", preset.c_str(), seed,
                     f.status().ToString().c_str());
        return 1;
      }
      Print(absl::StrCat(preset, "/", seed), *f);
      std::fflush(stdout);
      all.push_back(*f);
    }
    Figures median;
    median.feasible = -1;  // printed blank; the count of feasible seeds is in the line below
    const auto field = [&](double Figures::*member) {
      std::vector<double> values;
      for (const Figures& f : all) values.push_back(f.*member);
      median.*member = Median(values);
    };
    for (double Figures::*member :
         {&Figures::fitness, &Figures::genes_at_bound, &Figures::rows_over_tau_max,
          &Figures::rows_stopped, &Figures::growth_unlimited, &Figures::growth_table4,
          &Figures::recovery_payload, &Figures::median_J_table4, &Figures::wall_time}) {
      field(member);
    }
    Print(absl::StrCat(preset, " median"), median);
    int feasible = 0;
    for (const Figures& f : all) feasible += f.feasible == 1 ? 1 : 0;
    std::printf("%s: %d of %d seeds meet every hard requirement\n", preset.c_str(), feasible,
                seeds);
  }
  return 0;
}
