// bench_search: the project's search algorithms against pagmo2's on the project's own fitness,
// the paper and default presets' (client/files/presets.h), at equal budgets of evaluations.
// Every algorithm searches the preset's search-space box; the first B evaluations it asks for
// are simulated and any beyond are refused (search_budget.h), so a run's result is the best
// fitness among its first B evaluations, whatever the algorithm reports (search_runs.h).
// Per (objective, budget) it prints, over the seeds, each algorithm's median, min and max best
// fitness, its median evaluations used (<= B: pagmo may stop on its own tolerances) and its
// median CPU seconds (the whole process, every thread). Then per (objective, budget) the
// project's best median over pagmo's best median (< 1: the project's is better), and in how
// many seeds each of the project's algorithms beats `random` run with the same seed.
//   bench_search [--budgets B,...] [--seeds N] [--first-seed K] [--objectives paper,default]
//                [--algorithms NAME,...] [--threads N] [--json]
// Defaults: budgets 1236,4963,20000; seeds 1..10, 1..5 from a budget of 20000 up (--seeds N:
// 1..N at every budget; --first-seed K: K..N); both objectives; every algorithm; 1 thread. --json
// prints every run and the summary as one JSON document instead of the tables. Progress goes to
// stderr.
#include <algorithm>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "CLI/CLI.hpp"
#include "absl/status/statusor.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "client/files/presets.h"
#include "nlohmann/json.hpp"
#include "tests/bench/preset_run.h"
#include "tests/bench/search_runs.h"
#include "worker/flags/flag_or_env.h"
#include "worker/sim/portable_libm.h"

namespace {

using namespace pumatune;

struct Flags {
  std::vector<int64_t> budgets = {1236, 4963, 20000};
  std::optional<int> seeds;
  int first_seed = 1;  // the seeds run are first_seed..N
  std::vector<std::string> objectives = {"paper", "default"};
  std::vector<const bench::SearchAlgorithm*> algorithms;  // table order; empty: all
  int threads = 1;
  bool json = false;
};

int SeedsFor(const Flags& flags, int64_t budget) {
  return flags.seeds.value_or(budget >= 20000 ? 5 : 10);
}

// A CLI11 check that a comma-separated list's every item passes `item_ok` (and that no item is
// given twice, if `distinct`); `expected` says what an item must be.
CLI::Validator ListOf(const std::function<bool(const std::string&)>& item_ok,
                      const std::string& expected, bool distinct) {
  return CLI::Validator(
      [item_ok, expected, distinct](std::string& value) {
        const std::vector<std::string> items = absl::StrSplit(value, ',');
        for (size_t k = 0; k < items.size(); ++k) {
          const bool repeated = distinct && std::find(items.begin(), items.begin() + k, items[k]) !=
                                                items.begin() + k;
          if (!item_ok(items[k]) || repeated) {
            return absl::StrCat("expected a comma-separated list of ", expected,
                                distinct ? ", each once" : "", ", got '", value, "'");
          }
        }
        return std::string();
      },
      "");
}

// Flags from argv into `flags`; the exit code when the process should exit now (2 for a bad flag
// or value, with a message naming it).
std::optional<int> ParseFlags(int argc, char** argv, Flags& flags) {
  CLI::App app(
      "The project's search algorithms against pagmo2's on the paper and default presets' "
      "fitness, at equal budgets of evaluations. Progress goes to stderr.",
      "bench_search");
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  std::vector<std::string> algorithm_names;
  for (const bench::SearchAlgorithm& a : bench::SearchAlgorithms()) {
    algorithm_names.push_back(a.name);
  }
  const std::vector<std::string> preset_names = cli::PresetNames();
  std::string budgets, objectives, algorithms;
  int seeds = 0;
  app.add_option("--budgets", budgets, "Budgets of evaluations [default: 1236,4963,20000]")
      ->type_name("B,...")
      ->check(ListOf(
          [](const std::string& item) {
            int64_t budget = 0;
            return absl::SimpleAtoi(item, &budget) && budget >= 1;
          },
          "integers >= 1", false));
  app.add_option("--first-seed", flags.first_seed,
                 "Start the seeds at K (seeds K..N), to add seeds to an earlier run [default: 1]")
      ->type_name("K")
      ->transform(pumatune::flags::IntegerAtLeast(1));
  app.add_option("--seeds", seeds,
                 "Seeds 1..N at every budget [default: 1..10, 1..5 from a budget of 20000 up]")
      ->type_name("N")
      ->transform(pumatune::flags::IntegerAtLeast(1));
  app.add_option("--objectives", objectives, "Presets whose fitness is searched [default: both]")
      ->type_name("paper,default")
      ->check(ListOf(
          [&](const std::string& item) {
            return std::find(preset_names.begin(), preset_names.end(), item) != preset_names.end();
          },
          absl::StrCat("presets (", absl::StrJoin(preset_names, ", "), ")"), false));
  app.add_option("--algorithms", algorithms,
                 absl::StrCat("Algorithms run, listed in the tables' order: ",
                              absl::StrJoin(algorithm_names, ","), " [default: all]"))
      ->type_name("NAME,...")
      ->check(ListOf(
          [&](const std::string& item) {
            return std::find(algorithm_names.begin(), algorithm_names.end(), item) !=
                   algorithm_names.end();
          },
          "algorithm names", true));
  app.add_option("--threads", flags.threads, "Threads simulating the project's batches")
      ->type_name("N")
      ->capture_default_str()
      ->transform(pumatune::flags::IntegerAtLeast(1));
  app.add_flag("--json", flags.json,
               "Print every run and the summary as one JSON document instead of the tables");
  if (std::optional<int> exit_code = pumatune::flags::Parse(app, argc, argv)) return exit_code;

  if (app.count("--budgets") > 0) {
    flags.budgets.clear();
    for (absl::string_view item : absl::StrSplit(budgets, ',')) {
      int64_t budget = 0;
      (void)absl::SimpleAtoi(item, &budget);  // checked above
      flags.budgets.push_back(budget);
    }
  }
  if (app.count("--seeds") > 0) flags.seeds = seeds;
  for (const int64_t budget : flags.budgets) {
    if (flags.first_seed > SeedsFor(flags, budget)) {
      std::fprintf(stderr,
                   "bench_search: --first-seed %d is above the last seed, %d, at budget %lld\n",
                   flags.first_seed, SeedsFor(flags, budget), static_cast<long long>(budget));
      return 2;
    }
  }
  if (app.count("--objectives") > 0) {
    std::vector<std::string> items = absl::StrSplit(objectives, ',');
    flags.objectives = std::move(items);
  }
  std::vector<std::string> chosen = algorithm_names;
  if (app.count("--algorithms") > 0) {
    std::vector<std::string> items = absl::StrSplit(algorithms, ',');
    chosen = std::move(items);
  }
  for (const bench::SearchAlgorithm& a : bench::SearchAlgorithms()) {
    if (std::find(chosen.begin(), chosen.end(), a.name) != chosen.end()) {
      flags.algorithms.push_back(&a);
    }
  }
  return std::nullopt;
}

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// One algorithm's runs at one (objective, budget), by seed 1..N.
struct Runs {
  const bench::SearchAlgorithm* algorithm;
  std::vector<bench::SearchRun> by_seed;
};

struct Figures {
  double median = 0, min = 0, max = 0, median_evaluations = 0, median_cpu_s = 0;
  std::optional<int> beats_random;  // seeds whose best is below random's; pumatune's only
};

Figures FiguresOf(const Runs& runs, const Runs* random) {
  std::vector<double> best, evaluations, cpu;
  for (const bench::SearchRun& r : runs.by_seed) {
    best.push_back(r.best);
    evaluations.push_back(static_cast<double>(r.evaluations));
    cpu.push_back(r.cpu_s);
  }
  Figures f{Median(best),
            *std::min_element(best.begin(), best.end()),
            *std::max_element(best.begin(), best.end()),
            Median(evaluations),
            Median(cpu),
            {}};
  if (random != nullptr && runs.algorithm->family == bench::Family::kPumatune) {
    f.beats_random = 0;
    for (size_t s = 0; s < best.size(); ++s) {
      if (best[s] < random->by_seed[s].best) ++*f.beats_random;
    }
  }
  return f;
}

// One (objective, budget): every algorithm's runs and figures.
struct Group {
  std::string objective;
  int64_t budget = 0;
  int first_seed = 1;
  std::vector<Runs> runs;
  std::vector<Figures> figures;  // of runs[a]

  // The algorithm of the family with the lowest median, or nullopt if none ran.
  std::optional<size_t> BestOf(bench::Family family) const {
    std::optional<size_t> best;
    for (size_t a = 0; a < runs.size(); ++a) {
      if (runs[a].algorithm->family == family &&
          (!best.has_value() || figures[a].median < figures[*best].median)) {
        best = a;
      }
    }
    return best;
  }
  // The best pumatune median over the best pagmo median, and which algorithms they are.
  struct Ratio {
    double value;
    size_t pumatune, pagmo;
  };
  std::optional<Ratio> PumatuneOverPagmo() const {
    const std::optional<size_t> pumatune = BestOf(bench::Family::kPumatune);
    const std::optional<size_t> pagmo = BestOf(bench::Family::kPagmo);
    if (!pumatune.has_value() || !pagmo.has_value()) return std::nullopt;
    return Ratio{figures[*pumatune].median / figures[*pagmo].median, *pumatune, *pagmo};
  }
};

void Summarize(Group& g) {
  const Runs* random = nullptr;
  for (const Runs& r : g.runs) {
    if (r.algorithm->family == bench::Family::kRandom) random = &r;
  }
  for (const Runs& r : g.runs) g.figures.push_back(FiguresOf(r, random));
}

void PrintTable(const Group& g) {
  std::printf("\n%s, budget %lld, seeds %d..%zu\n", g.objective.c_str(),
              static_cast<long long>(g.budget), g.first_seed,
              g.first_seed + g.runs.front().by_seed.size() - 1);
  std::printf("%-10s %-8s %12s %12s %12s %8s %9s\n", "algorithm", "family", "median", "min", "max",
              "evals", "cpu_s");
  for (size_t a = 0; a < g.runs.size(); ++a) {
    const Figures& f = g.figures[a];
    std::printf("%-10s %-8s %12.6g %12.6g %12.6g %8.0f %9.2f\n", g.runs[a].algorithm->name.c_str(),
                bench::FamilyName(g.runs[a].algorithm->family), f.median, f.min, f.max,
                f.median_evaluations, f.median_cpu_s);
  }
  std::fflush(stdout);
}

void PrintSummary(const std::vector<Group>& groups) {
  std::printf(
      "\nratio: the best pumatune median over the best pagmo median (< 1: pumatune's is lower);\n"
      "beats random: seeds in which the algorithm's best is below random's on the same seed\n");
  for (const Group& g : groups) {
    std::string line = absl::StrCat(g.objective, ", budget ", g.budget, ":");
    if (const std::optional<Group::Ratio> ratio = g.PumatuneOverPagmo()) {
      absl::StrAppend(&line, " ratio ", absl::StrFormat("%.4g", ratio->value), " (",
                      g.runs[ratio->pumatune].algorithm->name, " / ",
                      g.runs[ratio->pagmo].algorithm->name, ")");
    }
    for (size_t a = 0; a < g.runs.size(); ++a) {
      if (!g.figures[a].beats_random.has_value()) continue;
      absl::StrAppend(&line, "; ", g.runs[a].algorithm->name, " beats random ",
                      *g.figures[a].beats_random, "/", g.runs[a].by_seed.size());
    }
    std::printf("%s\n", line.c_str());
  }
}

nlohmann::ordered_json Json(const Flags& flags, const std::vector<Group>& groups) {
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  nlohmann::ordered_json summary = nlohmann::ordered_json::array();
  for (const Group& g : groups) {
    nlohmann::ordered_json algorithms = nlohmann::ordered_json::array();
    for (size_t a = 0; a < g.runs.size(); ++a) {
      const bench::SearchAlgorithm& algorithm = *g.runs[a].algorithm;
      for (size_t s = 0; s < g.runs[a].by_seed.size(); ++s) {
        const bench::SearchRun& r = g.runs[a].by_seed[s];
        runs.push_back({{"objective", g.objective},
                        {"budget", g.budget},
                        {"algorithm", algorithm.name},
                        {"family", bench::FamilyName(algorithm.family)},
                        {"seed", g.first_seed + static_cast<int>(s)},
                        {"best", r.best},
                        {"evaluations", r.evaluations},
                        {"cpu_s", r.cpu_s},
                        {"wall_s", r.wall_s}});
      }
      const Figures& f = g.figures[a];
      nlohmann::ordered_json j = {{"algorithm", algorithm.name},
                                  {"family", bench::FamilyName(algorithm.family)},
                                  {"median", f.median},
                                  {"min", f.min},
                                  {"max", f.max},
                                  {"median_evaluations", f.median_evaluations},
                                  {"median_cpu_s", f.median_cpu_s}};
      if (f.beats_random.has_value()) {
        j["beats_random"] = static_cast<double>(*f.beats_random) / g.runs[a].by_seed.size();
      }
      algorithms.push_back(j);
    }
    nlohmann::ordered_json j = {{"objective", g.objective},
                                {"budget", g.budget},
                                {"first_seed", g.first_seed},
                                {"seeds", g.runs.front().by_seed.size()},
                                {"algorithms", algorithms}};
    if (const std::optional<Group::Ratio> ratio = g.PumatuneOverPagmo()) {
      j["best_pumatune"] = g.runs[ratio->pumatune].algorithm->name;
      j["best_pagmo"] = g.runs[ratio->pagmo].algorithm->name;
      j["ratio"] = ratio->value;
    }
    summary.push_back(j);
  }
  return {{"threads", flags.threads}, {"runs", runs}, {"summary", summary}};
}

int Run(const Flags& flags) {
  std::vector<Group> groups;
  for (const std::string& name : flags.objectives) {
    absl::StatusOr<v1::JobSpec> spec = cli::Preset(name);
    absl::StatusOr<bench::CompiledPreset> objective =
        spec.ok() ? bench::CompilePreset(*spec) : spec.status();
    if (!objective.ok()) {
      std::fprintf(stderr, "bench_search: %s: %s\n", name.c_str(),
                   objective.status().ToString().c_str());
      return 1;
    }
    for (const int64_t budget : flags.budgets) {
      Group g{name, budget, flags.first_seed, {}, {}};
      for (const bench::SearchAlgorithm* algorithm : flags.algorithms) {
        Runs runs{algorithm, {}};
        for (int seed = flags.first_seed; seed <= SeedsFor(flags, budget); ++seed) {
          absl::StatusOr<bench::SearchRun> run =
              bench::RunSearch(*algorithm, *objective, budget, seed, flags.threads);
          if (!run.ok()) {
            std::fprintf(stderr, "bench_search: %s, budget %lld, %s, seed %d: %s\n", name.c_str(),
                         static_cast<long long>(budget), algorithm->name.c_str(), seed,
                         run.status().ToString().c_str());
            return 1;
          }
          std::fprintf(stderr,
                       "bench_search: %s, budget %lld, %s, seed %d: best %.6g, %lld evaluations, "
                       "%.2f s CPU, %.2f s wall\n",
                       name.c_str(), static_cast<long long>(budget), algorithm->name.c_str(), seed,
                       run->best, static_cast<long long>(run->evaluations), run->cpu_s,
                       run->wall_s);
          runs.by_seed.push_back(*run);
        }
        g.runs.push_back(std::move(runs));
      }
      Summarize(g);
      if (!flags.json) PrintTable(g);
      groups.push_back(std::move(g));
    }
  }
  if (flags.json) {
    std::printf("%s\n", Json(flags, groups).dump(2).c_str());
  } else {
    PrintSummary(groups);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  pumatune::sim::UsePortableLibm(argv);  // libm as on every other machine (portable_libm.h)
  Flags flags;
  if (std::optional<int> exit_code = ParseFlags(argc, argv, flags)) return *exit_code;
  return Run(flags);
}
