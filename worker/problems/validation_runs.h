// The validation set (sim/validation.h) for an MRAC tuning job's genome or for gains, as the
// proto's Validation. No gRPC here: the coordinator validates a finished job's best with it, and
// `pumatune validate --gains` runs it in process.
#pragma once

#include <vector>

#include "absl/status/statusor.h"
#include "pumatune/v1/job.pb.h"
#include "worker/control/gains.h"
#include "worker/robot/model.h"
#include "worker/sim/closed_loop.h"
#include "worker/sim/validation.h"

namespace pumatune::problems {

v1::Validation ValidationToProto(const std::vector<sim::ValidationRow>& rows);

// `gains` on `model` with `options`' reference model and adaptation.
absl::StatusOr<v1::Validation> ValidateGains(const robot::Model& model,
                                             const control::MracGains& gains,
                                             const sim::SimOptions& options);

// `genome` (problem units of mrac's parameterization) on mrac's nominal model with its
// adaptation; errors as TuningFromProto and control::GainsFromGenome.
absl::StatusOr<v1::Validation> ValidateGenome(const v1::MracTuning& mrac,
                                              const std::vector<double>& genome);

}  // namespace pumatune::problems
