// The verification of an MRAC tuning job's best (issue "A simulation the GA cannot fool"): the
// genome re-simulated on the job's own scenarios at tolerances 100 times tighter, so that a best
// whose fitness is an artefact of the integrator shows as a difference.
#pragma once

#include <vector>

#include "absl/status/statusor.h"
#include "pumatune/v1/job.pb.h"

namespace pumatune::server {

// How much tighter the verification's tolerances are than the job's.
inline constexpr double kVerifyToleranceFactor = 100;

// The scenarios of `mrac` with dopri5 at rtol / 100 and atol / 100 (rtol no lower than the
// solver's 1e-14); an RK4 scenario gets dopri5 at the default tolerances / 100.
v1::MracTuning TightenedTolerances(const v1::MracTuning& mrac);

// The fitness of `genome` (problem units) on TightenedTolerances(mrac), as a worker computes it.
absl::StatusOr<double> VerifyFitness(const v1::MracTuning& mrac, const std::vector<double>& genome);

}  // namespace pumatune::server
