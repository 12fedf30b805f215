#include "server/jobs/run/verification.h"

#include <algorithm>

#include "worker/problems/tuning_from_proto.h"
#include "worker/sim/scenario.h"
#include "worker/sim/tuning.h"

namespace pumatune::server {

v1::MracTuning TightenedTolerances(const v1::MracTuning& mrac) {
  v1::MracTuning tight = mrac;
  if (tight.scenarios_size() == 0) tight.add_scenarios()->set_name("step");
  for (v1::WeightedScenario& ws : *tight.mutable_scenarios()) {
    const bool rk4 = ws.solver() == v1::SOLVER_RK4;
    const double rtol = ws.has_rtol() && !rk4 ? ws.rtol() : sim::kDefaultRtol;
    const double atol = ws.has_atol() && !rk4 ? ws.atol() : sim::kDefaultAtol;
    ws.set_solver(v1::SOLVER_DOPRI5);
    ws.set_rtol(std::max(sim::kMinRtol, rtol / kVerifyToleranceFactor));
    ws.set_atol(atol / kVerifyToleranceFactor);
  }
  return tight;
}

absl::StatusOr<double> VerifyFitness(const v1::MracTuning& mrac,
                                     const std::vector<double>& genome) {
  absl::StatusOr<problems::Tuning> problem = problems::TuningFromProto(TightenedTolerances(mrac));
  if (!problem.ok()) return problem.status();
  for (sim::WeightedScenario& ws : problem->problem.scenarios) {
    ws.scenario.solver.max_steps_per_second *= kVerifyStepBudgetFactor;
  }
  absl::StatusOr<sim::TuningEvaluation> evaluation =
      sim::Evaluate(problem->problem, problem->plants, genome);
  if (!evaluation.ok()) return evaluation.status();
  return evaluation->fitness;
}

}  // namespace pumatune::server
