// The report of a path job (paper §IV–V, SPEC 6): Fig. 20, the GA convergence of chosen points,
// and Fig. 21, the desired and the tracked flange path, from the coordinator's GetPath.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "client/report/section.h"
#include "pumatune/v1/coordinator.pb.h"

namespace pumatune::cli::report {

struct PathReport {
  std::vector<Section> sections;
  std::vector<Table> tables;  // the summary, and the chosen points' waypoints
};

// The points whose convergence Fig. 20 shows: `requested`, or the first and the last of the
// path's `points` (the paper shows "point 147 to 148", its last). INVALID_ARGUMENT "--points: ..."
// for a point outside 1..points.
absl::StatusOr<std::vector<uint32_t>> ChoosePoints(const std::vector<uint32_t>& requested,
                                                   uint32_t points);

// Writes the .dat files of Figs. 20–21 to `dir` and returns the sections that plot them.
absl::StatusOr<PathReport> WritePathData(const v1::GetPathResponse& path,
                                         const std::vector<uint32_t>& points,
                                         const std::string& dir);

}  // namespace pumatune::cli::report
