// ObjectivesFromSpec: the objective vectors of an MRAC tuning job's NSGA-II islands, as totals
// over weighted scenarios and plant variants (mean or worst) and as single diagnostics, with the
// hard requirements' violation; and ZDT1's.
#include "server/jobs/spec/objectives_spec.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "worker/problems/tuning_from_proto.h"
#include "worker/sim/tuning.h"

namespace pumatune::server {
namespace {

// step (weight 2) and sinusoid (weight 1, a hard overshoot bound), on two payload variants.
v1::JobSpec TwoScenariosTwoPlants(v1::Aggregation aggregation) {
  v1::JobSpec spec;
  v1::MracTuning& mrac = *spec.mutable_mrac();
  v1::WeightedScenario& step = *mrac.add_scenarios();
  step.set_name("step");
  step.set_weight(2);
  v1::WeightedScenario& sinusoid = *mrac.add_scenarios();
  sinusoid.set_name("sinusoid");
  v1::Requirement& overshoot = *sinusoid.add_requirements();
  overshoot.set_kind(v1::REQUIREMENT_KIND_OVERSHOOT);
  overshoot.set_bound(5);
  mrac.add_variants()->set_payload_kg(1);
  mrac.add_variants()->set_payload_kg(2);
  mrac.set_aggregation(aggregation);
  for (int k = 0; k < 2; ++k) spec.mutable_ga()->add_algorithms(v1::ISLAND_ALGORITHM_NSGA2);
  spec.mutable_ga()->add_objectives("J");
  spec.mutable_ga()->add_objectives("sinusoid[1].v0.max_tau3");
  spec.mutable_ga()->add_objectives("effort");
  return spec;
}

// Diagnostics d_i = i + 1 in the layout of the spec's problem, and the names of that layout.
// The objectives of an MRAC job, from its tuning problem as CompileJob builds it.
absl::StatusOr<JobObjectives> MracObjectives(const v1::JobSpec& spec) {
  const absl::StatusOr<problems::Tuning> mrac = problems::TuningFromProto(spec.mrac());
  if (!mrac.ok()) return mrac.status();
  return ObjectivesFromSpec(spec, &*mrac);
}

std::vector<std::string> Names(const v1::JobSpec& spec) {
  return sim::DiagnosticNames(problems::TuningFromProto(spec.mrac())->problem);
}

std::vector<double> Ramp(size_t n) {
  std::vector<double> d(n);
  for (size_t i = 0; i < n; ++i) d[i] = static_cast<double>(i + 1);
  return d;
}

double At(const std::vector<std::string>& names, const std::vector<double>& d,
          const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  EXPECT_NE(it, names.end()) << name;
  return d[it - names.begin()];
}

TEST(ObjectivesSpec, MracTotalsAreWeightedOverScenariosAndAggregatedOverPlants) {
  for (const v1::Aggregation aggregation : {v1::AGGREGATION_MEAN, v1::AGGREGATION_WORST}) {
    const v1::JobSpec spec = TwoScenariosTwoPlants(aggregation);
    const absl::StatusOr<JobObjectives> objectives = MracObjectives(spec);
    ASSERT_TRUE(objectives.ok()) << objectives.status();
    EXPECT_EQ(objectives->names,
              (std::vector<std::string>{"J", "sinusoid[1].v0.max_tau3", "effort"}));
    ASSERT_EQ(objectives->multi_objective.count, 3);
    const std::vector<std::string> names = Names(spec);
    const std::vector<double> d = Ramp(names.size());
    std::vector<double> f(3);
    double violation = -1;
    objectives->multi_objective.objectives(d, absl::MakeSpan(f), violation);

    const bool worst = aggregation == v1::AGGREGATION_WORST;
    auto total = [&](const std::string& term) {
      const double s0 = At(names, d, "step[0].v0." + term), s1 = At(names, d, "step[0].v1." + term);
      const double n0 = At(names, d, "sinusoid[1].v0." + term);
      const double n1 = At(names, d, "sinusoid[1].v1." + term);
      return 2 * (worst ? std::max(s0, s1) : (s0 + s1) / 2) +
             (worst ? std::max(n0, n1) : (n0 + n1) / 2);
    };
    EXPECT_DOUBLE_EQ(f[0], total("J"));
    EXPECT_EQ(f[1], At(names, d, "sinusoid[1].v0.max_tau3"));
    EXPECT_DOUBLE_EQ(f[2], total("effort"));
    EXPECT_EQ(violation, d.back());  // hard_violation, the last diagnostic
    EXPECT_EQ(names.back(), "hard_violation");

    // A diagnostics vector too short to read is the worst there is.
    objectives->multi_objective.objectives(std::vector<double>(d.size() - 1, 0.0),
                                           absl::MakeSpan(f), violation);
    EXPECT_EQ(f, std::vector<double>(3, std::numeric_limits<double>::max()));
    EXPECT_EQ(violation, std::numeric_limits<double>::max());
  }
}

TEST(ObjectivesSpec, SoftRequirementsLeaveTheDominationUnconstrained) {
  v1::JobSpec spec = TwoScenariosTwoPlants(v1::AGGREGATION_MEAN);
  spec.mutable_mrac()->mutable_scenarios(1)->mutable_requirements(0)->set_soft(true);
  const absl::StatusOr<JobObjectives> objectives = MracObjectives(spec);
  ASSERT_TRUE(objectives.ok()) << objectives.status();
  const std::vector<double> d = Ramp(Names(spec).size());
  std::vector<double> f(3);
  double violation = -1;
  objectives->multi_objective.objectives(d, absl::MakeSpan(f), violation);
  EXPECT_EQ(violation, 0);
}

TEST(ObjectivesSpec, Zdt1AndTheRefusals) {
  v1::JobSpec zdt1;
  zdt1.mutable_benchmark()->set_function(v1::BENCHMARK_FUNCTION_ZDT1);
  zdt1.mutable_ga()->add_objectives("f2");
  zdt1.mutable_ga()->add_objectives("f1");
  const absl::StatusOr<JobObjectives> objectives = ObjectivesFromSpec(zdt1, nullptr);
  ASSERT_TRUE(objectives.ok()) << objectives.status();
  std::vector<double> f(2);
  double violation = -1;
  objectives->multi_objective.objectives(std::vector<double>{0.25, 0.75}, absl::MakeSpan(f),
                                         violation);
  EXPECT_EQ(f, (std::vector<double>{0.75, 0.25}));
  EXPECT_EQ(violation, 0);

  v1::JobSpec sphere;
  sphere.mutable_benchmark()->set_function(v1::BENCHMARK_FUNCTION_SPHERE);
  sphere.mutable_ga()->add_objectives("f1");
  sphere.mutable_ga()->add_objectives("f2");
  EXPECT_EQ(ObjectivesFromSpec(sphere, nullptr).status().message(),
            "spec.ga.objectives: this benchmark has one objective; a multi-objective benchmark "
            "job needs function ZDT1");
  v1::JobSpec nine = zdt1;
  for (int j = 0; j < 7; ++j) nine.mutable_ga()->add_objectives("f" + std::to_string(j + 3));
  EXPECT_EQ(ObjectivesFromSpec(nine, nullptr).status().message(),
            "spec.ga.objectives: nsga2 islands need 2 to 8 objectives, got 9");
}

}  // namespace
}  // namespace pumatune::server
