// bench_tune: runs a preset's tuning job (client/files/presets.h) as the coordinator compiles it,
// with the island GA in process on a thread pool instead of workers. Prints the best fitness per
// generation, the final fitness, the best genome, the number of evaluations, the wall time and
// the evaluations per second.
//   bench_tune [--preset paper|default] [--seed N] [--actuators unlimited|table4]
//              [--generations N] [--threads N] [--json]
// --actuators overrides every scenario's actuators; --generations the preset's budget.
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "CLI/CLI.hpp"
#include "nlohmann/json.hpp"
#include "tests/bench/preset_run.h"
#include "worker/flags/flag_or_env.h"
#include "worker/sim/portable_libm.h"
#include "worker/sim/tuning.h"

namespace {

using namespace pumatune;

struct Flags {
  std::string preset = "paper";
  uint64_t seed = 1;
  std::optional<v1::ActuatorMode> actuators;
  uint32_t generations = 0;  // 0: the preset's
  int threads = std::max(1u, std::thread::hardware_concurrency());
  bool json = false;
};

// Flags from argv into `flags`; the exit code when the process should exit now (2 for a bad flag
// or value, with a message naming it).
std::optional<int> ParseFlags(int argc, char** argv, Flags& flags) {
  CLI::App app(
      "Runs a preset's tuning job as the coordinator compiles it, with the island GA in "
      "process on a thread pool instead of workers.",
      "bench_tune");
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  std::string actuators;
  app.add_option("--preset", flags.preset, "The preset (client/files/presets.h)")
      ->capture_default_str()
      ->check(CLI::IsMember({"paper", "default"}));
  app.add_option("--seed", flags.seed, "The job's seed")
      ->type_name("N")
      ->capture_default_str()
      ->transform(pumatune::flags::IntegerAtLeast<uint64_t>(0));
  app.add_option("--actuators", actuators,
                 "Overrides every scenario's actuators [default: the preset's]")
      ->check(CLI::IsMember({"unlimited", "table4"}));
  app.add_option("--generations", flags.generations, "Overrides the preset's budget of generations")
      ->type_name("N")
      ->transform(pumatune::flags::IntegerAtLeast<uint32_t>(1));
  app.add_option("--threads", flags.threads,
                 "Threads evaluating the GA's candidates [default: one per core]")
      ->type_name("N")
      ->transform(pumatune::flags::IntegerAtLeast(1));
  app.add_flag("--json", flags.json, "Print one JSON object");
  if (std::optional<int> exit_code = pumatune::flags::Parse(app, argc, argv)) return exit_code;
  if (!actuators.empty()) {
    flags.actuators =
        actuators == "table4" ? v1::ACTUATOR_MODE_TABLE4 : v1::ACTUATOR_MODE_UNLIMITED;
  }
  return std::nullopt;
}

int Run(const Flags& flags) {
  const absl::StatusOr<bench::PresetRun> run = bench::RunPreset(
      {flags.preset, flags.seed, flags.actuators, flags.generations, flags.threads},
      [&](int generation, double best, int64_t evaluations) {
        if (!flags.json) {
          std::printf("generation %2d  best %.9g  evaluations %lld\n", generation, best,
                      static_cast<long long>(evaluations));
        }
      });
  if (!run.ok()) {
    std::fprintf(stderr, "bench_tune: %s\n", run.status().ToString().c_str());
    return 1;
  }
  const ga::Problem& problem = run->problem;
  const ga::Outcome* outcome = &run->outcome;
  const double wall = run->wall_time;
  const std::vector<double>& best_per_generation = run->best_per_generation;
  const std::vector<int64_t>& evaluations_per_generation = run->evaluations_per_generation;
  const std::vector<ga::Gene>& genes = problem.genes();
  const std::vector<std::string> diagnostic_names = sim::DiagnosticNames(run->mrac.problem);
  const double rate = outcome->evaluations / wall;

  if (flags.json) {
    nlohmann::ordered_json j;
    j["preset"] = flags.preset;
    j["seed"] = flags.seed;
    j["actuators"] =
        flags.actuators.has_value() ? v1::ActuatorMode_Name(*flags.actuators) : "preset";
    j["threads"] = flags.threads;
    j["islands"] = run->spec.ga().islands();
    j["population_size"] = run->spec.ga().population_size();
    j["generations"] = run->spec.stopping().generations();
    j["best_J_per_generation"] = best_per_generation;
    j["evaluations_per_generation"] = evaluations_per_generation;
    j["final_J"] = outcome->fitness;
    j["stop_reason"] = std::string(ga::StopReasonName(outcome->reason));
    nlohmann::ordered_json genome, bounds, diagnostics;
    for (size_t g = 0; g < genes.size(); ++g) {
      genome[genes[g].name] = outcome->genome[g];
      bounds[genes[g].name] = {genes[g].lo, genes[g].hi, genes[g].log_scale ? "log" : "linear"};
    }
    for (size_t d = 0; d < outcome->diagnostics.size(); ++d) {
      diagnostics[diagnostic_names[d]] = outcome->diagnostics[d];
    }
    j["best_genome"] = genome;
    j["bounds"] = bounds;
    j["best_diagnostics"] = diagnostics;
    j["evaluations"] = outcome->evaluations;
    j["wall_time_s"] = wall;
    j["evaluations_per_s"] = rate;
    std::printf("%s\n", j.dump().c_str());
    return 0;
  }
  std::printf("final J %.9g (%s, generation %d, island %d)\n", outcome->fitness,
              std::string(ga::StopReasonName(outcome->reason)).c_str(), outcome->generation,
              outcome->island);
  std::printf("best genome (bounds):\n");
  for (size_t g = 0; g < genes.size(); ++g) {
    std::printf("  %-6s %14.6g   [%g, %g]%s\n", genes[g].name.c_str(), outcome->genome[g],
                genes[g].lo, genes[g].hi, genes[g].log_scale ? " log" : "");
  }
  std::printf("evaluations %lld, wall time %.2f s, %.1f evaluations/s on %d threads\n",
              static_cast<long long>(outcome->evaluations), wall, rate, flags.threads);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  pumatune::sim::UsePortableLibm(argv);  // libm as on every other machine (portable_libm.h)
  Flags flags;
  if (std::optional<int> exit_code = ParseFlags(argc, argv, flags)) return *exit_code;
  return Run(flags);
}
