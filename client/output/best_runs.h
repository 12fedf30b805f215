// The best individual of an MRAC tuning job run by run, from the diagnostics its worker stored
// (the layout of sim::DiagnosticNames): each (scenario, plant) with J, the other objective terms,
// its objective and each requirement's violation, then the totals and whether the best is
// feasible. For `pumatune show`.
#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "pumatune/v1/ga.pb.h"
#include "pumatune/v1/job.pb.h"

namespace pumatune::cli {

// The table, then "objective 0.0123, hard violation 0: feasible" (or "...: infeasible", read
// from the fitness as client/output/fitness_text.h reads it). FAILED_PRECONDITION when the
// diagnostics do not have the layout of `mrac`'s problem.
absl::StatusOr<std::string> BestRunsTable(const v1::MracTuning& mrac, const v1::Individual& best);

}  // namespace pumatune::cli
