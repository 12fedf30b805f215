// bench_scaling: how fast a search reaches a target fitness on W workers, at equal quality, on a
// virtual clock (issue 37, item 4). Every evaluation is computed for real, in process, on this
// thread; its cost is its measured CPU time (and, as a second clock, its solver steps,
// scaling_cost.h); W virtual workers take the candidates as the search releases them
// (virtual_cluster.h, virtual_executor.h), so a time is the makespan W real workers would see,
// without dispatch costs. Two searches on the default preset's fitness (scaling_runs.h): the
// project's default preset (`default`, or `default-Kx` on K islands of its island with
// --islands K), and pagmo2's archipelago of W cmaes-14 islands with ring migration
// (`pagmo-archipelago-cmaes-14`). Per (search, W, target) it prints the virtual time at which
// the best so far first reached the target, the speedup over W = 1 of the same search, the
// efficiency (speedup / W), the evaluations spent and the best at the end.
//   bench_scaling [--budget N] [--seed N] [--workers W,...] [--targets F,...]
//                 [--islands K] [--algorithm cmaes|ga] [--only default|pagmo] [--trace FILE]
//                 [--json]
//   bench_scaling --merge FILE... [--workers W,...] [--targets F,...] [--only default|pagmo]
//                 [--json]
// Defaults: budget 20000, seed 1, workers 1,2,4,...,256, targets 1.17,0.815 (pagmo2's best
// medians at 4,963 and 20,000 evaluations, tests/bench/README.md), the preset's own islands,
// both searches. --trace writes every task's release, cost and completion per W on both clocks
// (scaling_timeline.h). Progress goes to stderr. --merge runs nothing: it reads the rows of
// earlier --json documents (scaling_results.h) and prints them as one run would, the other
// flags selecting rows.
#include <algorithm>
#include <cmath>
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
#include "absl/strings/str_split.h"
#include "client/files/presets.h"
#include "server/ga/options.h"
#include "tests/bench/preset_run.h"
#include "tests/bench/scaling_results.h"
#include "tests/bench/scaling_runs.h"
#include "tests/bench/scaling_timeline.h"
#include "worker/flags/flag_or_env.h"
#include "worker/sim/portable_libm.h"

namespace {

using namespace pumatune;

struct Flags {
  std::vector<std::string> merge;  // files of earlier runs; empty: run the searches
  int64_t budget = 20000;
  int seed = 1;
  std::vector<int> workers = {1, 2, 4, 8, 16, 32, 64, 128, 256};
  std::vector<double> targets = {1.17, 0.815};
  bool workers_given = false, targets_given = false;
  int islands = 0;        // 0: the preset's own
  std::string algorithm;  // "cmaes", "ga" or empty: the preset's
  std::string only;       // "default", "pagmo" or empty: both
  std::string trace;
  bool json = false;
};

// A CLI11 check that a comma-separated list's every item parses with `parse` (and that no item
// is given twice); `expected` says what an item must be.
template <typename T>
CLI::Validator ListOf(const std::function<bool(absl::string_view, T&)>& parse,
                      const std::string& expected) {
  return CLI::Validator(
      [parse, expected](std::string& value) {
        std::vector<T> items;
        for (absl::string_view item : absl::StrSplit(value, ',')) {
          T parsed{};
          if (!parse(item, parsed) ||
              std::find(items.begin(), items.end(), parsed) != items.end()) {
            return absl::StrCat("expected a comma-separated list of ", expected,
                                ", each once, got '", value, "'");
          }
          items.push_back(parsed);
        }
        return std::string();
      },
      "");
}

bool ParseWorkers(absl::string_view item, int& w) {
  return absl::SimpleAtoi(item, &w) && w >= 1 && w <= (1 << 20);
}
bool ParseTarget(absl::string_view item, double& f) {
  return absl::SimpleAtod(item, &f) && std::isfinite(f);
}

template <typename T>
std::vector<T> Items(const std::string& list, bool (*parse)(absl::string_view, T&)) {
  std::vector<T> out;
  for (absl::string_view item : absl::StrSplit(list, ',')) {
    T parsed{};
    (void)parse(item, parsed);  // checked by ListOf
    out.push_back(parsed);
  }
  return out;
}

// Flags from argv into `flags`; the exit code when the process should exit now (2 for a bad flag
// or value, with a message naming it).
std::optional<int> ParseFlags(int argc, char** argv, Flags& flags) {
  CLI::App app(
      "How fast the default preset's search and pagmo2's archipelago reach a target fitness on "
      "W workers, on a virtual clock of measured evaluation costs. Progress goes to stderr.",
      "bench_scaling");
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  std::string workers, targets;
  CLI::Option* budget =
      app.add_option("--budget", flags.budget, "Evaluations per run, over all islands")
          ->type_name("N")
          ->capture_default_str()
          ->transform(pumatune::flags::IntegerAtLeast<int64_t>(1));
  CLI::Option* seed = app.add_option("--seed", flags.seed, "The searches' seed")
                          ->type_name("N")
                          ->capture_default_str()
                          ->transform(pumatune::flags::IntegerAtLeast(1));
  app.add_option("--workers", workers, "Virtual workers W [default: 1,2,4,8,16,32,64,128,256]")
      ->type_name("W,...")
      ->check(ListOf<int>(ParseWorkers, "integers in 1..1048576"));
  app.add_option("--targets", targets, "Target fitness values [default: 1.17,0.815]")
      ->type_name("F,...")
      ->check(ListOf<double>(ParseTarget, "finite numbers"));
  CLI::Option* islands =
      app.add_option("--islands", flags.islands,
                     "Run the default search on K islands of its island (ring migration, as the "
                     "preset migrates), named default-Kx [default: the preset's own]")
          ->type_name("K")
          ->transform(pumatune::flags::IntegerAtLeast(1));
  CLI::Option* algorithm =
      app.add_option("--algorithm", flags.algorithm,
                     "The islands' algorithm: the preset's CMA-ES island, or GA islands of its "
                     "population (default-Kx-ga) [default: cmaes]")
          ->check(CLI::IsMember({"cmaes", "ga"}));
  app.add_option("--only", flags.only, "Run (or merge) one search only [default: both]")
      ->check(CLI::IsMember({"default", "pagmo"}));
  CLI::Option* trace =
      app.add_option("--trace", flags.trace,
                     "Write each task's release, cost, start and completion per W to FILE")
          ->type_name("FILE");
  app.add_option("--merge", flags.merge,
                 "Run nothing: print the rows in these files, which earlier --json runs printed "
                 "(--workers, --targets and --only select rows)")
      ->type_name("FILE")
      ->expected(1, -1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->check(CLI::Validator(CLI::ExistingFile).description(""))
      ->excludes(budget)
      ->excludes(seed)
      ->excludes(trace)
      ->excludes(islands)
      ->excludes(algorithm);
  app.add_flag("--json", flags.json, "Print the rows as one JSON document instead of the tables");
  if (std::optional<int> exit_code = pumatune::flags::Parse(app, argc, argv)) return exit_code;
  flags.workers_given = app.count("--workers") > 0;
  flags.targets_given = app.count("--targets") > 0;
  if (flags.workers_given) flags.workers = Items<int>(workers, ParseWorkers);
  if (flags.targets_given) flags.targets = Items<double>(targets, ParseTarget);
  return std::nullopt;
}

std::string Or(const std::optional<double>& value, const char* format, const char* unset) {
  return value.has_value() ? absl::StrFormat(format, *value) : std::string(unset);
}

// One table per (search, seed, budget), rows by workers, then target from the highest.
void PrintTables(const std::vector<bench::ScalingRow>& rows) {
  const std::vector<bench::Speedup> speedups = bench::Speedups(rows);
  std::string group;
  for (size_t k = 0; k < rows.size(); ++k) {
    const bench::ScalingRow& r = rows[k];
    const bench::Speedup& s = speedups[k];
    const std::string this_group =
        absl::StrFormat("%s, seed %d, budget %d", r.search, r.seed, r.budget);
    if (this_group != group) {
      group = this_group;
      std::printf("\n%s\n%7s %10s %12s %8s %6s %14s %8s %6s %6s %12s\n", group.c_str(), "workers",
                  "target", "time_s", "speedup", "eff", "time_steps", "speedup", "eff", "evals",
                  "best");
    }
    std::printf(
        "%7d %10.6g %12s %8s %6s %14s %8s %6s %6lld %12.6g\n", r.workers, r.target,
        Or(r.time_to_target, "%.4g", "never").c_str(), Or(s.speedup, "%.3g", "-").c_str(),
        Or(s.efficiency, "%.3f", "-").c_str(), Or(r.steps_to_target, "%.6g", "never").c_str(),
        Or(s.speedup_steps, "%.3g", "-").c_str(), Or(s.efficiency_steps, "%.3f", "-").c_str(),
        static_cast<long long>(r.evaluations), r.best);
  }
  std::printf(
      "\ntime_s: virtual s on the clock of measured CPU times; time_steps: the same on the clock "
      "of weighted solver steps; speedup: over W = 1 of the same search, seed and budget; eff: "
      "speedup / W\n");
}

void Print(const Flags& flags, std::vector<bench::ScalingRow> rows) {
  // Searches as run (the default's first), then seed, budget, workers, and targets from the
  // highest.
  std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
    return std::make_tuple(!bench::IsDefaultSearch(a.search), a.search, a.seed, a.budget, a.workers,
                           -a.target) < std::make_tuple(!bench::IsDefaultSearch(b.search), b.search,
                                                        b.seed, b.budget, b.workers, -b.target);
  });
  if (flags.json) {
    std::printf("%s\n", bench::RowsJson(rows).dump(2).c_str());
  } else {
    PrintTables(rows);
  }
}

int Run(const Flags& flags) {
  absl::StatusOr<v1::JobSpec> spec = cli::Preset("default");
  absl::StatusOr<bench::CompiledPreset> objective =
      spec.ok() ? bench::CompilePreset(*spec) : spec.status();
  if (!objective.ok()) {
    std::fprintf(stderr, "bench_scaling: the default preset: %s\n",
                 objective.status().ToString().c_str());
    return 1;
  }
  std::FILE* trace_file = nullptr;
  if (!flags.trace.empty()) {
    trace_file = std::fopen(flags.trace.c_str(), "w");
    if (trace_file == nullptr) {
      std::fprintf(stderr, "bench_scaling: --trace: cannot write '%s'\n", flags.trace.c_str());
      return 2;
    }
  }
  bench::Trace trace(trace_file);
  bench::ScalingOptions options{flags.workers, flags.targets, flags.budget, flags.seed};
  if (flags.islands > 0 || !flags.algorithm.empty()) {
    options.islands = flags.islands > 0 ? flags.islands : objective->options.islands;
    options.algorithm = flags.algorithm == "ga" ? ga::Algorithm::kGa : ga::Algorithm::kCmaes;
  }
  std::vector<bench::ScalingRow> rows;
  using RunFn = absl::StatusOr<std::vector<bench::ScalingRow>> (*)(
      const bench::CompiledPreset&, const bench::ScalingOptions&, bench::Trace&);
  const std::pair<const char*, RunFn> searches[] = {{"default", bench::RunDefaultScaling},
                                                    {"pagmo", bench::RunPagmoScaling}};
  int exit_code = 0;
  for (const auto& [name, run] : searches) {
    if (!flags.only.empty() && flags.only != name) continue;
    absl::StatusOr<std::vector<bench::ScalingRow>> ran = run(*objective, options, trace);
    if (!ran.ok()) {
      std::fprintf(stderr, "bench_scaling: %s: %s\n", name, ran.status().ToString().c_str());
      exit_code = 1;
      break;
    }
    for (const bench::ScalingRow& r : *ran) {
      if (r.target == flags.targets.front()) {
        std::fprintf(stderr,
                     "bench_scaling: %s, W %d, seed %d, budget %lld: best %.6g after %lld "
                     "evaluations, %.2f s CPU in evaluations\n",
                     r.search.c_str(), r.workers, r.seed, static_cast<long long>(r.budget), r.best,
                     static_cast<long long>(r.evaluations), r.cpu_s);
      }
    }
    rows.insert(rows.end(), ran->begin(), ran->end());
  }
  if (trace_file != nullptr && std::fclose(trace_file) != 0) {
    std::fprintf(stderr, "bench_scaling: --trace: cannot write '%s'\n", flags.trace.c_str());
    return 1;
  }
  if (exit_code != 0) return exit_code;
  Print(flags, std::move(rows));
  return 0;
}

// Whether the flags select `r`: its search, workers and target among those given (any, for a
// flag not given).
bool Selected(const Flags& flags, const bench::ScalingRow& r) {
  const auto listed = [](const auto& list, const auto& item) {
    return std::find(list.begin(), list.end(), item) != list.end();
  };
  return (flags.only.empty() || (flags.only == "default") == bench::IsDefaultSearch(r.search)) &&
         (!flags.workers_given || listed(flags.workers, r.workers)) &&
         (!flags.targets_given || listed(flags.targets, r.target));
}

// --merge: the selected rows of the files. A row recorded twice (search, workers, target, seed,
// budget) must agree on what the seed determines, its best, evaluations and time on the steps
// clock (its CPU-clock time is measured and may differ; the first file's is kept); exit code 2
// otherwise, or for a file that cannot be read, or when no row is selected.
int Merge(const Flags& flags) {
  struct Source {
    bench::ScalingRow row;
    std::string path;
  };
  using Key = std::tuple<std::string, int, double, int, int64_t>;
  std::map<Key, Source> selected;
  for (const std::string& path : flags.merge) {
    absl::StatusOr<std::vector<bench::ScalingRow>> rows = bench::ReadRows(path);
    if (!rows.ok()) {
      std::fprintf(stderr, "bench_scaling: --merge: %s\n",
                   std::string(rows.status().message()).c_str());
      return 2;
    }
    for (bench::ScalingRow& r : *rows) {
      if (!Selected(flags, r)) continue;
      const Key key{r.search, r.workers, r.target, r.seed, r.budget};
      const auto [it, inserted] = selected.try_emplace(key, Source{r, path});
      const bench::ScalingRow& kept = it->second.row;
      if (!inserted && (kept.best != r.best || kept.evaluations != r.evaluations ||
                        kept.steps_to_target != r.steps_to_target)) {
        std::fprintf(
            stderr,
            "bench_scaling: --merge: %s, W %d, target %.17g, seed %d, budget %lld: '%s' "
            "says best %.17g after %lld evaluations, target at %s steps, '%s' best "
            "%.17g after %lld, at %s\n",
            r.search.c_str(), r.workers, r.target, r.seed, static_cast<long long>(r.budget),
            it->second.path.c_str(), kept.best, static_cast<long long>(kept.evaluations),
            Or(kept.steps_to_target, "%.17g", "never").c_str(), path.c_str(), r.best,
            static_cast<long long>(r.evaluations), Or(r.steps_to_target, "%.17g", "never").c_str());
        return 2;
      }
    }
  }
  if (selected.empty()) {
    std::fprintf(stderr, "bench_scaling: --merge: the flags select no row of these files\n");
    return 2;
  }
  std::vector<bench::ScalingRow> rows;
  for (const auto& [key, source] : selected) rows.push_back(source.row);
  Print(flags, std::move(rows));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  pumatune::sim::UsePortableLibm(argv);  // libm as on every other machine (portable_libm.h)
  Flags flags;
  if (std::optional<int> exit_code = ParseFlags(argc, argv, flags)) return *exit_code;
  return flags.merge.empty() ? Run(flags) : Merge(flags);
}
