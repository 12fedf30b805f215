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

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "nlohmann/json.hpp"
#include "tests/bench/preset_run.h"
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

constexpr char kUsage[] =
    "usage: bench_tune [--preset paper|default] [--seed N] [--actuators unlimited|table4] "
    "[--generations N] [--threads N] [--json]\n";

// Flags from argv; an error message for a bad one.
absl::StatusOr<Flags> ParseFlags(int argc, char** argv) {
  Flags flags;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--json") {
      flags.json = true;
      continue;
    }
    if (i + 1 >= argc) return absl::InvalidArgumentError(absl::StrCat(flag, ": missing value"));
    const std::string value = argv[++i];
    const std::string bad = absl::StrCat(flag, ": bad value '", value, "'");
    if (flag == "--preset") {
      if (value != "paper" && value != "default") return absl::InvalidArgumentError(bad);
      flags.preset = value;
    } else if (flag == "--seed") {
      if (!absl::SimpleAtoi(value, &flags.seed)) return absl::InvalidArgumentError(bad);
    } else if (flag == "--actuators") {
      if (value == "unlimited") {
        flags.actuators = v1::ACTUATOR_MODE_UNLIMITED;
      } else if (value == "table4") {
        flags.actuators = v1::ACTUATOR_MODE_TABLE4;
      } else {
        return absl::InvalidArgumentError(bad);
      }
    } else if (flag == "--generations") {
      if (!absl::SimpleAtoi(value, &flags.generations) || flags.generations < 1) {
        return absl::InvalidArgumentError(bad);
      }
    } else if (flag == "--threads") {
      if (!absl::SimpleAtoi(value, &flags.threads) || flags.threads < 1) {
        return absl::InvalidArgumentError(bad);
      }
    } else {
      return absl::InvalidArgumentError(absl::StrCat(flag, ": unknown flag"));
    }
  }
  return flags;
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
  absl::StatusOr<Flags> flags = ParseFlags(argc, argv);
  if (!flags.ok()) {
    std::fprintf(stderr, "bench_tune: %s\n%s", std::string(flags.status().message()).c_str(),
                 kUsage);
    return 2;
  }
  return Run(*flags);
}
