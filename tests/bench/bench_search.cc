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
//   bench_search --merge FILE... [--budgets B,...] [--seeds N] [--first-seed K]
//                [--objectives ...] [--algorithms NAME,...] [--json]
// Defaults: budgets 1236,4963,20000; seeds 1..10, 1..5 from a budget of 20000 up (--seeds N:
// 1..N at every budget; --first-seed K: K..N); both objectives; every algorithm; 1 thread. --json
// prints every run and the summary as one JSON document instead of the tables. Progress goes to
// stderr. --merge runs nothing: it reads the runs of earlier --json documents (search_results.h)
// and prints their tables and summary as one run would, the other flags selecting which runs.
#include <algorithm>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <tuple>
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
#include "tests/bench/search_results.h"
#include "tests/bench/search_runs.h"
#include "worker/flags/flag_or_env.h"
#include "worker/sim/portable_libm.h"

namespace {

using namespace pumatune;

struct Flags {
  std::vector<std::string> merge;  // files of earlier runs; empty: run the searches
  bool budgets_given = false, objectives_given = false;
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
  CLI::Option* threads =
      app.add_option("--threads", flags.threads, "Threads simulating the project's batches")
          ->type_name("N")
          ->capture_default_str()
          ->transform(pumatune::flags::IntegerAtLeast(1));
  app.add_option("--merge", flags.merge,
                 "Run nothing: print the tables and summary of the runs in these files, which "
                 "earlier --json runs printed (the other flags select runs; no default budgets "
                 "or seeds)")
      ->type_name("FILE")
      ->expected(1, -1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->check(CLI::Validator(CLI::ExistingFile).description(""))
      ->excludes(threads);
  app.add_flag("--json", flags.json,
               "Print every run and the summary as one JSON document instead of the tables");
  if (std::optional<int> exit_code = pumatune::flags::Parse(app, argc, argv)) return exit_code;

  flags.budgets_given = app.count("--budgets") > 0;
  flags.objectives_given = app.count("--objectives") > 0;
  if (flags.budgets_given) {
    flags.budgets.clear();
    for (absl::string_view item : absl::StrSplit(budgets, ',')) {
      int64_t budget = 0;
      (void)absl::SimpleAtoi(item, &budget);  // checked above
      flags.budgets.push_back(budget);
    }
  }
  if (app.count("--seeds") > 0) flags.seeds = seeds;
  for (const int64_t budget : flags.budgets) {
    if (flags.merge.empty() && flags.first_seed > SeedsFor(flags, budget)) {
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

// One algorithm's runs at one (objective, budget), by seed.
struct Runs {
  const bench::SearchAlgorithm* algorithm;
  std::map<int, bench::SearchRun> by_seed;
};

struct Figures {
  double median = 0, min = 0, max = 0, median_evaluations = 0, median_cpu_s = 0;
  // Of the seeds random also ran (pumatune's only): in how many the best is below random's.
  std::optional<int> beats_random;
  int paired_with_random = 0;
};

Figures FiguresOf(const Runs& runs, const Runs* random) {
  std::vector<double> best, evaluations, cpu;
  for (const auto& [seed, r] : runs.by_seed) {
    best.push_back(r.best);
    evaluations.push_back(static_cast<double>(r.evaluations));
    cpu.push_back(r.cpu_s);
  }
  Figures f{Median(best),
            *std::min_element(best.begin(), best.end()),
            *std::max_element(best.begin(), best.end()),
            Median(evaluations),
            Median(cpu),
            {},
            0};
  if (random != nullptr && runs.algorithm->family == bench::Family::kPumatune) {
    f.beats_random = 0;
    for (const auto& [seed, r] : runs.by_seed) {
      const auto paired = random->by_seed.find(seed);
      if (paired == random->by_seed.end()) continue;
      ++f.paired_with_random;
      if (r.best < paired->second.best) ++*f.beats_random;
    }
  }
  return f;
}

// "1-5, 7": the seeds any algorithm of `runs` ran.
std::string SeedRanges(const std::vector<Runs>& runs) {
  std::vector<int> seeds;
  for (const Runs& r : runs) {
    for (const auto& [seed, run] : r.by_seed) seeds.push_back(seed);
  }
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  std::vector<std::string> ranges;
  for (size_t k = 0; k < seeds.size();) {
    size_t end = k;
    while (end + 1 < seeds.size() && seeds[end + 1] == seeds[end] + 1) ++end;
    ranges.push_back(end == k ? absl::StrCat(seeds[k]) : absl::StrCat(seeds[k], "-", seeds[end]));
    k = end + 1;
  }
  return absl::StrJoin(ranges, ", ");
}

// One (objective, budget): every algorithm's runs and figures.
struct Group {
  std::string objective;
  int64_t budget = 0;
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
  // The lowest best of any run of the group: F, the best value known here.
  double LowestSeen() const {
    double lowest = figures.front().min;
    for (const Figures& f : figures) lowest = std::min(lowest, f.min);
    return lowest;
  }
  // The same ratio on the medians' excess over F, (median_pumatune - F) / (median_pagmo - F):
  // near an objective's floor, where converged searches share most of their value, it compares
  // what they leave above the best known. Unset when pagmo's median is F itself.
  std::optional<double> ExcessRatio() const {
    const std::optional<Ratio> ratio = PumatuneOverPagmo();
    if (!ratio.has_value()) return std::nullopt;
    const double F = LowestSeen();
    const double pagmo_excess = figures[ratio->pagmo].median - F;
    if (!(pagmo_excess > 0)) return std::nullopt;
    return (figures[ratio->pumatune].median - F) / pagmo_excess;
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
  std::printf("\n%s, budget %lld, seeds %s\n", g.objective.c_str(),
              static_cast<long long>(g.budget), SeedRanges(g.runs).c_str());
  std::printf("%-10s %-8s %3s %12s %12s %12s %8s %9s\n", "algorithm", "family", "n", "median",
              "min", "max", "evals", "cpu_s");
  for (size_t a = 0; a < g.runs.size(); ++a) {
    const Figures& f = g.figures[a];
    std::printf("%-10s %-8s %3zu %12.6g %12.6g %12.6g %8.0f %9.2f\n",
                g.runs[a].algorithm->name.c_str(), bench::FamilyName(g.runs[a].algorithm->family),
                g.runs[a].by_seed.size(), f.median, f.min, f.max, f.median_evaluations,
                f.median_cpu_s);
  }
  std::fflush(stdout);
}

void PrintSummary(const std::vector<Group>& groups) {
  std::printf(
      "\nratio: the best pumatune median over the best pagmo median (< 1: pumatune's is lower);\n"
      "excess ratio: the same on each median's excess over F, the lowest best of the group's runs;"
      "\nbeats random: seeds in which the algorithm's best is below random's on the same seed\n");
  for (const Group& g : groups) {
    std::vector<std::string> parts;
    if (const std::optional<Group::Ratio> ratio = g.PumatuneOverPagmo()) {
      std::string part = absl::StrCat("ratio ", absl::StrFormat("%.4g", ratio->value), " (",
                                      g.runs[ratio->pumatune].algorithm->name, " / ",
                                      g.runs[ratio->pagmo].algorithm->name, ")");
      if (const std::optional<double> excess = g.ExcessRatio()) {
        absl::StrAppend(&part, ", excess ratio ", absl::StrFormat("%.4g", *excess), " over F ",
                        absl::StrFormat("%.6g", g.LowestSeen()));
      }
      parts.push_back(std::move(part));
    }
    for (size_t a = 0; a < g.runs.size(); ++a) {
      if (!g.figures[a].beats_random.has_value()) continue;
      parts.push_back(absl::StrCat(g.runs[a].algorithm->name, " beats random ",
                                   *g.figures[a].beats_random, "/",
                                   g.figures[a].paired_with_random));
    }
    if (parts.empty()) {
      parts.push_back(
          "nothing to compare: a ratio needs a pumatune and a pagmo algorithm, "
          "beats random a pumatune and a random one");
    }
    const std::string line =
        absl::StrCat(g.objective, ", budget ", g.budget, ": ", absl::StrJoin(parts, "; "));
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
      for (const auto& [seed, r] : g.runs[a].by_seed) {
        runs.push_back(bench::RunJson({g.objective, g.budget, &algorithm, seed, r}));
      }
      const Figures& f = g.figures[a];
      nlohmann::ordered_json j = {{"algorithm", algorithm.name},
                                  {"family", bench::FamilyName(algorithm.family)},
                                  {"seeds", g.runs[a].by_seed.size()},
                                  {"median", f.median},
                                  {"min", f.min},
                                  {"max", f.max},
                                  {"median_evaluations", f.median_evaluations},
                                  {"median_cpu_s", f.median_cpu_s}};
      if (f.beats_random.has_value()) {
        j["beats_random"] = *f.beats_random;
        j["paired_with_random"] = f.paired_with_random;
      }
      algorithms.push_back(j);
    }
    nlohmann::ordered_json j = {{"objective", g.objective},
                                {"budget", g.budget},
                                {"seeds", SeedRanges(g.runs)},
                                {"lowest_seen", g.LowestSeen()},
                                {"algorithms", algorithms}};
    if (const std::optional<Group::Ratio> ratio = g.PumatuneOverPagmo()) {
      j["best_pumatune"] = g.runs[ratio->pumatune].algorithm->name;
      j["best_pagmo"] = g.runs[ratio->pagmo].algorithm->name;
      j["ratio"] = ratio->value;
      if (const std::optional<double> excess = g.ExcessRatio()) j["excess_ratio"] = *excess;
    }
    summary.push_back(j);
  }
  nlohmann::ordered_json document = {{"runs", runs}, {"summary", summary}};
  if (flags.merge.empty()) document["threads"] = flags.threads;
  return document;
}

// Summarizes a group whose runs are all in, and prints its table unless the output is JSON.
void Complete(const Flags& flags, Group& g) {
  Summarize(g);
  if (!flags.json) PrintTable(g);
}

// After every group's table: the summary, or the JSON document of every run and group.
void PrintEnd(const Flags& flags, const std::vector<Group>& groups) {
  if (flags.json) {
    std::printf("%s\n", Json(flags, groups).dump(2).c_str());
  } else {
    PrintSummary(groups);
  }
}

// Runs the searches the flags name, printing each group's table as soon as its runs are done.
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
      Group g{name, budget, {}, {}};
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
          runs.by_seed.emplace(seed, *run);
        }
        g.runs.push_back(std::move(runs));
      }
      Complete(flags, g);
      groups.push_back(std::move(g));
    }
  }
  PrintEnd(flags, groups);
  return 0;
}

// Whether the flags select `r`: its objective, budget and algorithm among those given (any, for
// a flag not given), its seed in first_seed..N (no upper end without --seeds).
bool Selected(const Flags& flags, const bench::RecordedRun& r) {
  const auto listed = [](const auto& list, const auto& item) {
    return std::find(list.begin(), list.end(), item) != list.end();
  };
  return (!flags.objectives_given || listed(flags.objectives, r.objective)) &&
         (!flags.budgets_given || listed(flags.budgets, r.budget)) &&
         listed(flags.algorithms, r.algorithm) && r.seed >= flags.first_seed &&
         (!flags.seeds.has_value() || r.seed <= *flags.seeds);
}

// --merge: the selected runs of the files, grouped by objective (in the order of --objectives,
// else as first seen) and budget (ascending), algorithms in the tables' order. A run recorded
// twice must agree on its best and evaluations (CPU time may differ); exit code 2 otherwise, or
// for a file that cannot be read, or when no run is selected.
int Merge(const Flags& flags) {
  struct Source {
    bench::RecordedRun run;
    std::string path;
  };
  // (objective, budget, algorithm's index in the tables, seed) -> the run
  using Key = std::tuple<std::string, int64_t, size_t, int>;
  std::map<Key, Source> selected;
  std::vector<std::string> objectives =
      flags.objectives_given ? flags.objectives : std::vector<std::string>();
  for (const std::string& path : flags.merge) {
    absl::StatusOr<std::vector<bench::RecordedRun>> runs = bench::ReadRecordedRuns(path);
    if (!runs.ok()) {
      std::fprintf(stderr, "bench_search: --merge: %s\n",
                   std::string(runs.status().message()).c_str());
      return 2;
    }
    for (bench::RecordedRun& r : *runs) {
      if (!Selected(flags, r)) continue;
      if (std::find(objectives.begin(), objectives.end(), r.objective) == objectives.end()) {
        objectives.push_back(r.objective);
      }
      const size_t index = r.algorithm - bench::SearchAlgorithms().data();
      const Key key{r.objective, r.budget, index, r.seed};
      const auto [it, inserted] = selected.try_emplace(key, Source{r, path});
      const bench::SearchRun& kept = it->second.run.run;
      if (!inserted && (kept.best != r.run.best || kept.evaluations != r.run.evaluations)) {
        std::fprintf(stderr,
                     "bench_search: --merge: %s, budget %lld, %s, seed %d: '%s' says best %.17g "
                     "after %lld evaluations, '%s' best %.17g after %lld\n",
                     r.objective.c_str(), static_cast<long long>(r.budget),
                     r.algorithm->name.c_str(), r.seed, it->second.path.c_str(), kept.best,
                     static_cast<long long>(kept.evaluations), path.c_str(), r.run.best,
                     static_cast<long long>(r.run.evaluations));
        return 2;
      }
    }
  }
  if (selected.empty()) {
    std::fprintf(stderr, "bench_search: --merge: the flags select no run of these files\n");
    return 2;
  }
  std::vector<Group> groups;
  for (const std::string& objective : objectives) {
    for (const auto& [key, source] : selected) {  // ordered by budget, then algorithm, then seed
      const bench::RecordedRun& r = source.run;
      if (r.objective != objective) continue;
      if (groups.empty() || groups.back().objective != objective ||
          groups.back().budget != r.budget) {
        groups.push_back(Group{objective, r.budget, {}, {}});
      }
      std::vector<Runs>& runs = groups.back().runs;
      if (runs.empty() || runs.back().algorithm != r.algorithm) runs.push_back({r.algorithm, {}});
      runs.back().by_seed.emplace(r.seed, r.run);
    }
  }
  for (Group& g : groups) Complete(flags, g);
  PrintEnd(flags, groups);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  pumatune::sim::UsePortableLibm(argv);  // libm as on every other machine (portable_libm.h)
  Flags flags;
  if (std::optional<int> exit_code = ParseFlags(argc, argv, flags)) return *exit_code;
  return flags.merge.empty() ? Run(flags) : Merge(flags);
}
