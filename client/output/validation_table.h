// A Validation (job.proto) as the table `pumatune validate` prints: one row per run with the
// worst joint's figures, and a last line of totals.
#pragma once

#include <string>
#include <vector>

#include "pumatune/v1/job.pb.h"

namespace pumatune::cli {

// Columns: scenario (its duration when not 5 s), actuators, plant, J vs xm, RMS and max of
// |theta_d - q| (worst joint, rad), peak |tau|/tau_max (worst joint), saturated (worst joint, %),
// overshoot (%), settling (s), growth or recovery (s), status (ok, diverged or stiff).
std::string ValidationTable(const v1::Validation& validation);

// Its parts, for other renderings (the report's HTML table).
std::vector<std::string> ValidationHeader();
std::vector<std::vector<std::string>> ValidationRows(const v1::Validation& validation);
// "12 runs: 0 diverged or stiff, 3 asking more than tau_max".
std::string ValidationSummary(const v1::Validation& validation);

}  // namespace pumatune::cli
