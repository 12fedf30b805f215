// `--pick knee | W1,W2,...`: which point of a Pareto front (GetParetoFrontRequest.pick_weights).
#pragma once

#include <string>

#include "absl/status/status.h"
#include "pumatune/v1/coordinator.pb.h"

namespace pumatune::cli {

// "knee" leaves the weights empty; otherwise comma-separated finite numbers >= 0. The
// coordinator checks their count against the job's objectives. INVALID_ARGUMENT names --pick.
absl::Status ParsePick(const std::string& text, v1::GetParetoFrontRequest& request);

}  // namespace pumatune::cli
