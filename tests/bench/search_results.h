// bench_search's runs as JSON records, written by one invocation and read back by a later one
// (`bench_search --merge`), so that runs split over processes, seeds or sessions give one table.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "nlohmann/json.hpp"
#include "tests/bench/search_runs.h"

namespace pumatune::bench {

// One run as bench_search records it: which algorithm, objective, budget and seed, and its result.
struct RecordedRun {
  std::string objective;  // a preset's name
  int64_t budget = 0;
  const SearchAlgorithm* algorithm = nullptr;  // one of SearchAlgorithms()
  int seed = 0;
  SearchRun run;
};

// {"objective", "budget", "algorithm", "family", "seed", "best", "evaluations", "cpu_s", "wall_s"}
nlohmann::ordered_json RunJson(const RecordedRun& r);

// The "runs" of a document bench_search --json printed. INVALID_ARGUMENT naming the file, the
// run's index and the field for anything else: unreadable or malformed JSON, a missing or
// mistyped field, an unknown algorithm or one whose family is not the recorded one, a budget or
// seed below 1, evaluations outside 0..budget, a best fitness that is not a number.
absl::StatusOr<std::vector<RecordedRun>> ReadRecordedRuns(const std::string& path);

}  // namespace pumatune::bench
