// Islands with migration (4 x N) against one population of 4N, at equal evaluation budgets
// (same children per generation, same generations), over 10 seeds on Rastrigin-10 and
// Sphere-30. Prints the median best fitness and evaluations; --json prints one JSON object.
//   bench_ga_functions [--json] [--seeds S] [--generations G]

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "CLI/CLI.hpp"
#include "absl/strings/str_format.h"
#include "server/ga/engine.h"
#include "server/ga/thread_pool_evaluator.h"
#include "tests/server/ga/test_support.h"
#include "worker/flags/flag_or_env.h"

namespace {

using pumatune::ga::Engine;
using pumatune::ga::Evaluation;
using pumatune::ga::Options;
using pumatune::ga::ThreadPoolEvaluator;

struct Function {
  const char* name;
  double (*f)(absl::Span<const double>);
  int n_genes;
  double bound;
};

struct Config {
  const char* name;
  int islands;
  int population_size;
  int elite_count;
};

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  bool json = false;
  int seeds = 10;
  int generations = 200;
  CLI::App app(
      "Islands with migration (4 x N) against one population of 4N at equal evaluation "
      "budgets, on Rastrigin-10 and Sphere-30.",
      "bench_ga_functions");
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.add_flag("--json", json, "Print one JSON object");
  app.add_option("--seeds", seeds, "Seeds 1..S per function and configuration")
      ->type_name("S")
      ->capture_default_str()
      ->transform(pumatune::flags::IntegerAtLeast(1));
  app.add_option("--generations", generations, "Generations of every run")
      ->type_name("G")
      ->capture_default_str()
      ->transform(pumatune::flags::IntegerAtLeast(1));
  if (std::optional<int> exit_code = pumatune::flags::Parse(app, argc, argv)) return *exit_code;
  const Function functions[] = {{"rastrigin10", pumatune::ga::testing::Rastrigin, 10, 5.12},
                                {"sphere30", pumatune::ga::testing::Sphere, 30, 5.12}};
  const Config configs[] = {{"islands_4x70", 4, 70, 10}, {"single_280", 1, 280, 40}};

  std::string out =
      absl::StrFormat("{\"seeds\": %d, \"generations\": %d, \"results\": [", seeds, generations);
  bool first = true;
  for (const Function& fn : functions) {
    for (const Config& cfg : configs) {
      ThreadPoolEvaluator pool =
          *ThreadPoolEvaluator::Create(1, [f = fn.f](absl::Span<const double> g) {
            return Evaluation{f(g), {}};
          });
      std::vector<double> best, evaluations;
      for (int s = 1; s <= seeds; ++s) {
        Options o;
        o.seed = static_cast<uint64_t>(s);
        o.islands = cfg.islands;
        o.population_size = cfg.population_size;
        o.elite_count = cfg.elite_count;
        o.stopping.generations = generations;
        o.stopping.stall_generations = generations;
        absl::StatusOr<Engine> engine = Engine::Create(
            pumatune::ga::testing::BoxProblem(fn.n_genes, -fn.bound, fn.bound), o, &pool);
        if (!engine.ok()) {
          std::fprintf(stderr, "%s\n", engine.status().ToString().c_str());
          return 1;
        }
        absl::StatusOr<pumatune::ga::Outcome> result = engine->Run();
        if (!result.ok()) {
          std::fprintf(stderr, "%s\n", result.status().ToString().c_str());
          return 1;
        }
        best.push_back(result->fitness);
        evaluations.push_back(static_cast<double>(result->evaluations));
      }
      const double median_best = Median(best);
      const double median_evaluations = Median(evaluations);
      if (!json) {
        std::printf("%-12s %-13s median best %-12.6g median evaluations %.0f (budget %d)\n",
                    fn.name, cfg.name, median_best, median_evaluations,
                    cfg.islands * cfg.population_size +
                        generations * cfg.islands * (cfg.population_size - cfg.elite_count));
      }
      out += absl::StrFormat(
          "%s{\"function\": \"%s\", \"config\": \"%s\", \"median_best\": %.17g, "
          "\"median_evaluations\": %.0f}",
          first ? "" : ", ", fn.name, cfg.name, median_best, median_evaluations);
      first = false;
    }
  }
  out += "]}";
  if (json) std::printf("%s\n", out.c_str());
  return 0;
}
