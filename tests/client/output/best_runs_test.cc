// `pumatune show`'s best run by run: the rows come from the stored diagnostics of a real
// evaluation, in the layout sim::DiagnosticNames gives, and an infeasible best says so.
#include "client/output/best_runs.h"

#include <gtest/gtest.h>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "client/output/text_table.h"
#include "worker/problems/tuning_from_proto.h"
#include "worker/robot/dynamics.h"
#include "worker/sim/tuning.h"

namespace pumatune::cli {
namespace {

// A 1 s step on the nominal arm and with a payload, with a settling-time requirement of 0.1 s
// that the hand-set gains miss.
v1::MracTuning Problem() {
  v1::MracTuning mrac;
  v1::WeightedScenario& step = *mrac.add_scenarios();
  step.set_name("step");
  step.set_duration_s(1);
  step.mutable_terms()->set_effort(0.5);
  v1::Requirement& settle = *step.add_requirements();
  settle.set_kind(v1::REQUIREMENT_KIND_SETTLING_TIME);
  settle.set_bound(0.1);
  mrac.add_variants();
  mrac.add_variants()->set_payload_kg(2.5);
  return mrac;
}

v1::Individual EvaluatedBest(const v1::MracTuning& mrac) {
  const problems::Tuning problem = *problems::TuningFromProto(mrac);
  robot::Data data;
  const control::ReferenceModel reference;
  const std::vector<double> genome = control::GenomeFromGains(control::HandTunedGains(
      robot::Crba(problem.model, data, robot::Qz()), reference.zeta, reference.omega));
  const sim::TuningEvaluation e = *sim::Evaluate(problem.problem, problem.plants, genome);
  v1::Individual best;
  best.set_fitness(e.fitness);
  for (double d : e.diagnostics) best.add_diagnostics(d);
  return best;
}

TEST(BestRuns, OneRowPerRunWithItsTermsAndViolations) {
  const v1::MracTuning mrac = Problem();
  const v1::Individual best = EvaluatedBest(mrac);
  ASSERT_GE(best.fitness(), sim::kInfeasible);
  const absl::StatusOr<std::string> table = BestRunsTable(mrac, best);
  ASSERT_TRUE(table.ok()) << table.status();
  EXPECT_TRUE(absl::StrContains(*table, "step [0]")) << *table;
  EXPECT_TRUE(absl::StrContains(*table, "payload 2.5 kg")) << *table;
  // Run 1's J and effort, as stored.
  EXPECT_TRUE(absl::StrContains(*table, FormatNumber(best.diagnostics(sim::kDiagnosticsPerRun))))
      << *table;
  EXPECT_TRUE(absl::StrContains(*table, FormatNumber(best.diagnostics(7)))) << *table;
  EXPECT_TRUE(absl::StrContains(*table, "settling <= 0.1 s: ")) << *table;
  EXPECT_TRUE(absl::EndsWith(
      *table, absl::StrCat(", hard violation ", FormatNumber(best.diagnostics().rbegin()[0]),
                           ": infeasible\n")))
      << *table;
}

TEST(BestRuns, DiagnosticsOfAnotherLayoutAreRefused) {
  const v1::MracTuning mrac = Problem();
  v1::Individual best = EvaluatedBest(mrac);
  best.mutable_diagnostics()->RemoveLast();
  EXPECT_EQ(BestRunsTable(mrac, best).status().code(), absl::StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace pumatune::cli
