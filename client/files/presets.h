// Job specs to submit without writing a job file (SPEC 5, paper Table 5): MRAC tuning of the step
// scenario on puma560-akb, 35 diagonal genes with the default bounds, unlimited actuators; per
// island 70 individuals, 10 elites, crossover fraction 0.8, rank scaling, stochastic uniform
// selection, scattered crossover, Gaussian mutation; 20 generations; migration forward of 0.2 of
// an island every 5 generations; seed 1.
//   paper:   1 island of 70 (the paper's run);
//   default: 4 islands of 70.
#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "pumatune/v1/job.pb.h"

namespace pumatune::cli {

std::vector<std::string> PresetNames();

// The preset's spec, with Table 5's values written out (the scenario's duration and step left
// to their defaults); INVALID_ARGUMENT "--preset: ..." for an unknown name.
absl::StatusOr<v1::JobSpec> Preset(const std::string& name);

}  // namespace pumatune::cli
