// A multi-objective job's Pareto front (GetParetoFrontResponse) for `pumatune pareto`, one row per
// point in the coordinator's order (by the first objective), the picked point marked.
#pragma once

#include <cstdint>
#include <string>

#include "nlohmann/json.hpp"
#include "pumatune/v1/coordinator.pb.h"

namespace pumatune::cli {

// What `--pick` asked for: "knee", or the weights it was given ("weights 1, 0.5").
std::string PickLabel(const v1::GetParetoFrontRequest& request);

// A title line, then an aligned table: "*" on the picked row, island, born (generation), each
// objective, violation (only when some point violates), fitness; numbers to 6 digits.
std::string ParetoTable(int64_t job_id, const v1::GetParetoFrontResponse& front,
                        const std::string& pick);

// CSV: picked (1 or 0), id, island, fitness, violation, each objective, each gene (problem
// units); numbers with round-trip precision (%.17g).
std::string ParetoCsv(const v1::GetParetoFrontResponse& front);

// {"job", "generation", "objectives": [names], "pick": "knee", "picked": index,
//  "points": [{"id", "island", "born", "fitness", "violation", "objectives": {name: value},
//              "genes": {name: value}}, ...]}.
nlohmann::ordered_json ParetoJson(int64_t job_id, const v1::GetParetoFrontResponse& front,
                                  const std::string& pick);

}  // namespace pumatune::cli
