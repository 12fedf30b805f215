// pumatune.v1.MracTuning (proto/pumatune/v1/job.proto) as a sim::TuningProblem, with the defaults
// its field comments state for fields left at 0. No gRPC here: the coordinator can validate a
// JobSpec's problem with the same conversion the worker evaluates.
#pragma once

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "pumatune/v1/job.pb.h"
#include "worker/robot/model.h"
#include "worker/sim/tuning.h"

namespace pumatune::problems {

struct MracProblem {
  sim::TuningProblem problem;  // passed sim::ValidateTuningProblem
  robot::Model model;          // robot::MakeModel(problem.model, problem.features)
};

// Defaults: model "puma560-akb"; no scenarios: one "step" of weight 1; weight unset: 1;
// duration_s 0: 5 s; dt_s 0: 1e-3 s; UNSPECIFIED enums: unlimited actuators, diagonal genome,
// J against the reference model, dopri5 (tolerances as SolverFromProto). Gene bounds are the GA's
// business and are ignored. INVALID_ARGUMENT names the field as a path below the spec, e.g.
// "mrac.scenarios[1].dt_s: ...".
absl::StatusOr<MracProblem> MracProblemFromProto(const v1::MracTuning& mrac);

// The solver fields that WeightedScenario and PathPlanning share: solver (UNSPECIFIED: dopri5),
// rtol and atol (unset: sim::kDefaultRtol, kDefaultAtol), max_step_s (0: duration / 50). The
// ranges are sim::ValidateSolverOptions's; here only an unknown enum value is an error, named
// "solver".
template <typename Message>
absl::StatusOr<sim::SolverOptions> SolverFromProto(const Message& m) {
  sim::SolverOptions solver;
  switch (m.solver()) {
    case v1::SOLVER_UNSPECIFIED:
    case v1::SOLVER_DOPRI5:
      solver.kind = sim::SolverKind::kDopri5;
      break;
    case v1::SOLVER_RK4:
      solver.kind = sim::SolverKind::kRk4;
      break;
    default:
      return absl::InvalidArgumentError(absl::StrCat("solver: unknown value ", m.solver()));
  }
  if (m.has_rtol()) solver.rtol = m.rtol();
  if (m.has_atol()) solver.atol = m.atol();
  solver.max_step = m.max_step_s();
  return solver;
}

// sim::ValidateSolverOptions with the proto's field names, below `prefix` (e.g. "spec.path.").
absl::Status ValidateSolverAs(const sim::SolverOptions& solver, double duration,
                              absl::string_view prefix);

}  // namespace pumatune::problems
