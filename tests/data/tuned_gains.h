// Tuned gains kept as test data (tests/data/*.json): best genomes the GA found with fixed-step
// RK4 at dt = 1 ms, before the error-controlled solver, by `bench_tune --preset paper --seed 1`.
#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "worker/control/gains.h"

namespace pumatune::testdata {

// "paper_seed1_unlimited": the paper preset's best (unlimited actuators);
// "paper_seed1_table4": the best with Table 4 actuators (Kp5 = 3000, Kv5 = 600, at their bounds).
absl::StatusOr<control::MracGains> TunedGains(const std::string& name);

// J of that genome on the step scenario when it was found (RK4, dt = 1 ms).
absl::StatusOr<double> TunedJRk4(const std::string& name);

}  // namespace pumatune::testdata
