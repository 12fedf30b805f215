// pumatune.v1.MracTuning (proto/pumatune/v1/job.proto) as a sim::TuningProblem, with the defaults
// its field comments state for fields left at 0. No gRPC here: the coordinator can validate a
// JobSpec's problem with the same conversion the worker evaluates.
#pragma once

#include <vector>

#include "absl/status/statusor.h"
#include "pumatune/v1/job.pb.h"
#include "worker/problems/proto_mapping.h"
#include "worker/problems/tuning_mapping.h"
#include "worker/robot/model.h"
#include "worker/sim/tuning.h"

namespace pumatune::problems {

// The MRAC tuning problem with the robot models it runs on, built once per spec.
struct Tuning {
  sim::TuningProblem problem;        // passed sim::ValidateTuningProblem
  robot::Model model;                // robot::MakeModel(problem.model, problem.features)
  std::vector<robot::Model> plants;  // sim::PlantModels(problem, model)
};

// Defaults: model "puma560-akb"; no scenarios: one "step" of weight 1; weight unset: 1;
// duration_s 0: 5 s; dt_s 0: 1e-3 s; UNSPECIFIED enums: unlimited actuators, diagonal genome,
// J against the reference model, dopri5 (tolerances as SolverFromProto); no terms: J alone; no
// variants: the nominal plant; the mean over variants; eq. 26's adaptation. Gene bounds are the
// GA's business and are ignored. INVALID_ARGUMENT names the field as a path below the spec, e.g.
// "mrac.scenarios[1].dt_s: ...".
absl::StatusOr<Tuning> TuningFromProto(const v1::MracTuning& mrac);

}  // namespace pumatune::problems
