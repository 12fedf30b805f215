// The objectives of a multi-objective job (GaOptions.objectives) resolved against the diagnostics
// its workers return, into what the NSGA-II islands minimise (ga::MultiObjective). The job's run
// and its Pareto queries build them from the same spec, so both see the same objective vectors.
#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "pumatune/v1/job.pb.h"
#include "server/ga/options.h"
#include "worker/problems/tuning_from_proto.h"

namespace pumatune::server {

// At most this many objectives per job.
inline constexpr int kMaxObjectives = 8;

// The totals an MRAC tuning job may name: term t summed over the scenarios,
// sum_k weight_k * aggregate_v t_kv with the job's aggregation (mean or worst) over the plants.
inline constexpr const char* kObjectiveTotals[] = {"J", "effort", "torque_rate", "saturation_time",
                                                   "objective"};

struct JobObjectives {
  std::vector<std::string> names;  // As the spec gives them.
  ga::MultiObjective multi_objective;
};

// spec.ga.objectives (2 to kMaxObjectives distinct names) for an MRAC tuning job (a total above
// or any name of sim::DiagnosticNames; hard requirements give the violation, "hard_violation")
// or a ZDT1 benchmark job ("f1", "f2"). multi_objective.nsga2 is left at its defaults. A
// diagnostics vector shorter than the problem's gives the worst value of every objective and
// violation. INVALID_ARGUMENT naming the field: "spec.ga.objectives[1]: unknown objective ...".
// `mrac` is an MRAC job's tuning problem (CompiledJob::mrac), built from spec.mrac; it is not read
// for other jobs.
absl::StatusOr<JobObjectives> ObjectivesFromSpec(const v1::JobSpec& spec,
                                                 const problems::Tuning* mrac);

}  // namespace pumatune::server
