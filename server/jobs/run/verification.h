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
// dopri5's error per step is O(h^5), so tolerances 100 times tighter take up to 100^(1/5) = 2.51
// times the steps: the verification's step budget is the job's times this (2.51 rounded up),
// lest a best that merely needs more steps be stopped as stiff. (A best of the 1 s step needed
// 1.9 times the steps of the job's tolerances, more than the job's budget left it.)
inline constexpr double kVerifyStepBudgetFactor = 2.6;

// The scenarios of `mrac` with dopri5 at rtol / 100 and atol / 100 (rtol no lower than the
// solver's 1e-14); an RK4 scenario gets dopri5 at the default tolerances / 100.
v1::MracTuning TightenedTolerances(const v1::MracTuning& mrac);

// The fitness of `genome` (problem units) on TightenedTolerances(mrac), as a worker computes it
// but with dopri5's step budget kVerifyStepBudgetFactor times larger.
absl::StatusOr<double> VerifyFitness(const v1::MracTuning& mrac, const std::vector<double>& genome);

}  // namespace pumatune::server
