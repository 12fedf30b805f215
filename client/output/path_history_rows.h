// A path job's records as rows for `pumatune history` (SPEC 6): one row per waypoint,
//   point, target_x, target_y, target_z (m), theta1..theta6 (the joint solution, rad), error_mm,
//   kinetic_energy (J), max_torque_ratio, fitness, generations, evaluations, within_tolerance
//   (0 or 1), wall_time_s
// or, for chosen points, one row per generation of their GA (Fig. 20):
//   point, generation, best, mean, evaluations
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "nlohmann/json.hpp"
#include "pumatune/v1/coordinator.pb.h"

namespace pumatune::cli {

struct NumberTable {
  std::vector<std::string> columns;
  std::vector<bool> integer;  // per column: printed as an integer
  std::vector<std::vector<double>> rows;
};

NumberTable WaypointRows(const v1::GetPathResponse& path);
NumberTable PointGenerationRows(const v1::GetPathResponse& path);

// CSV with a header; numbers with round-trip precision (%.17g).
std::string TableCsv(const NumberTable& table);
// Aligned columns, numbers to 6 significant digits.
std::string TableText(const NumberTable& table);
// {"job": ID, "rows": [{column: value, ...}, ...]}.
nlohmann::ordered_json TableJson(int64_t job_id, const NumberTable& table);

}  // namespace pumatune::cli
