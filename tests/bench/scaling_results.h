// bench_scaling's rows: one search's virtual time to one target on W virtual workers, as JSON
// written by one invocation and read back by a later one (`bench_scaling --merge`), and the
// speedups over W = 1 that a set of rows gives.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "nlohmann/json.hpp"

namespace pumatune::bench {

inline constexpr char kDefaultSearch[] = "default";
inline constexpr char kPagmoSearch[] = "pagmo-archipelago-cmaes-14";

// The default preset's search on K islands of its CMA-ES island, "default-Kx", or of GA islands,
// "default-Kx-ga" (bench_scaling --islands K [--algorithm ga]).
std::string DefaultSearchName(int islands, bool ga);
// Whether `search` is kDefaultSearch or one that DefaultSearchName gives.
bool IsDefaultSearch(absl::string_view search);

struct ScalingRow {
  std::string search;  // kDefaultSearch, DefaultSearchName's or kPagmoSearch
  int workers = 1;
  double target = 0;
  int seed = 1;
  int64_t budget = 0;  // of evaluations
  // When the best so far first reached `target` (fitness <= target): virtual s on the clock of
  // measured CPU times, and virtual weighted steps on the clock of StepCost (scaling_cost.h);
  // unset if it never did.
  std::optional<double> time_to_target;
  std::optional<double> steps_to_target;
  int64_t evaluations = 0;  // simulated, <= budget
  double best = 0;          // the lowest fitness simulated
  double cpu_s = 0;         // the measured CPU time of all its evaluations, s
};

// Of a row, over the row of the same search, target, seed and budget at workers = 1:
// speedup = time_to_target(1) / time_to_target(W) and efficiency = speedup / W, on either clock;
// unset where either time is, or there is no such row.
struct Speedup {
  std::optional<double> speedup, efficiency, speedup_steps, efficiency_steps;
};
std::vector<Speedup> Speedups(const std::vector<ScalingRow>& rows);

// {"rows": [{"search", "workers", "target", "time_to_target", "speedup", "efficiency",
// "evaluations", "best", "seed", "budget", "steps_to_target", "speedup_steps",
// "efficiency_steps", "cpu_s"}]}, unset values as null.
nlohmann::ordered_json RowsJson(const std::vector<ScalingRow>& rows);

// The rows of a document bench_scaling --json printed (speedups are recomputed, not read).
// INVALID_ARGUMENT naming the file, the row's index and the field for anything else: unreadable
// or malformed JSON, a missing or mistyped field, an unknown search, workers, seed or budget
// below 1, evaluations outside 0..budget, a time below 0.
absl::StatusOr<std::vector<ScalingRow>> ReadRows(const std::string& path);

}  // namespace pumatune::bench
