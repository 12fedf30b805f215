// A job's generation records as rows, one per generation and island, for `pumatune history`:
//   generation, island, best, mean, worst, std, evaluations, wall_time_s
#pragma once

#include <cstdint>
#include <string>

#include "nlohmann/json.hpp"
#include "pumatune/v1/coordinator.pb.h"

namespace pumatune::cli {

// CSV with that header; numbers with round-trip precision (%.17g).
std::string HistoryCsv(const v1::GetGenerationsResponse& history);

// An aligned table with the same columns, numbers to 6 significant digits. With `encoded` (an
// MRAC tuning job's history, client/output/fitness_text.h) an island's infeasible fitness reads
// as such, "infeasible, violation 0.31" (IslandCells), never as the raw penalty.
std::string HistoryTable(const v1::GetGenerationsResponse& history, bool encoded);

// {"job": ID, "rows": [{"generation": 0, "island": 0, "best": ..., "wall_time_s": ...}, ...]}.
nlohmann::ordered_json HistoryJson(int64_t job_id, const v1::GetGenerationsResponse& history);

}  // namespace pumatune::cli
