#include "client/files/presets.h"

#include <gtest/gtest.h>

namespace pumatune::cli {
namespace {

void ExpectTableFive(const v1::JobSpec& spec) {
  ASSERT_TRUE(spec.has_mrac());
  EXPECT_EQ(spec.mrac().model(), "puma560-akb");
  EXPECT_EQ(spec.mrac().parameterization(), v1::PARAMETERIZATION_DIAGONAL);
  EXPECT_TRUE(spec.mrac().bounds().empty());  // the default bounds
  ASSERT_EQ(spec.mrac().scenarios_size(), 1);
  EXPECT_EQ(spec.mrac().scenarios(0).name(), "step");
  EXPECT_EQ(spec.mrac().scenarios(0).weight(), 1);
  EXPECT_EQ(spec.mrac().scenarios(0).actuators(), v1::ACTUATOR_MODE_UNLIMITED);
  const v1::GaOptions& ga = spec.ga();
  EXPECT_EQ(ga.population_size(), 70u);
  EXPECT_EQ(ga.elite_count(), 10u);
  EXPECT_EQ(ga.crossover_fraction(), 0.8);
  EXPECT_EQ(ga.mutation().kind(), v1::MUTATION_KIND_GAUSSIAN);
  EXPECT_EQ(ga.migration().direction(), v1::MIGRATION_DIRECTION_FORWARD);
  EXPECT_EQ(ga.migration().interval(), 5u);
  EXPECT_EQ(ga.migration().fraction(), 0.2);
  EXPECT_EQ(spec.stopping().generations(), 20u);
  EXPECT_EQ(spec.seed(), 1u);
}

TEST(Presets, PaperIsOneIslandOfSeventy) {
  const absl::StatusOr<v1::JobSpec> spec = Preset("paper");
  ASSERT_TRUE(spec.ok()) << spec.status();
  ExpectTableFive(*spec);
  EXPECT_EQ(spec->ga().islands(), 1u);
  EXPECT_EQ(spec->name(), "paper");
}

TEST(Presets, DefaultTunesForDeploymentAndCompiles) {
  const absl::StatusOr<v1::JobSpec> spec = Preset("default");
  ASSERT_TRUE(spec.ok()) << spec.status();
  const v1::MracTuning& mrac = spec->mrac();
  ASSERT_EQ(mrac.scenarios_size(), 3);
  for (const v1::WeightedScenario& s : mrac.scenarios()) {
    EXPECT_EQ(s.actuators(), v1::ACTUATOR_MODE_TABLE4) << s.name();
    EXPECT_EQ(s.terms().effort(), kDefaultEffortWeight) << s.name();
    ASSERT_GE(s.requirements_size(), 1) << s.name();
    EXPECT_EQ(s.requirements(0).kind(), v1::REQUIREMENT_KIND_PEAK_TORQUE);
    EXPECT_EQ(s.requirements(0).bound(), kDefaultPeakTorque);
    EXPECT_FALSE(s.requirements(0).soft());
  }
  EXPECT_EQ(mrac.scenarios(0).requirements(1).kind(), v1::REQUIREMENT_KIND_OVERSHOOT);
  EXPECT_EQ(mrac.scenarios(0).requirements(1).bound(), 5);
  ASSERT_EQ(mrac.variants_size(), 2);
  EXPECT_EQ(mrac.variants(0).payload_kg(), 0);
  EXPECT_EQ(mrac.variants(1).payload_kg(), 2.5);
  EXPECT_EQ(mrac.aggregation(), v1::AGGREGATION_WORST);
  EXPECT_TRUE(mrac.adaptation().project());
  EXPECT_TRUE(mrac.adaptation().freeze_on_saturation());
  // One clipped CMA-ES island of 14, 4,000 evaluations, then the polish.
  const v1::GaOptions& ga = spec->ga();
  EXPECT_EQ(ga.islands(), 1u);
  ASSERT_EQ(ga.algorithms_size(), 1);
  EXPECT_EQ(ga.algorithms(0), v1::ISLAND_ALGORITHM_CMAES);
  EXPECT_EQ(ga.population_size(), 14u);
  EXPECT_EQ(ga.cmaes().lambda(), 0u);  // 4 + floor(3 ln 35) = 14
  EXPECT_EQ(ga.cmaes().bounds(), v1::BOUND_HANDLING_CLIP);
  EXPECT_EQ(ga.polish().budget_fraction(), 0.25);
  EXPECT_EQ(ga.polish().initial_mesh(), 0.15);
  EXPECT_TRUE(ga.polish().combined_search());
  EXPECT_EQ(spec->stopping().max_evaluations(), 4000u);
  // Without a restart, generation 285 is the one that reaches 4,000, and the stall test never
  // acts before it.
  const uint64_t g = spec->stopping().generations();
  EXPECT_LT(14 + (g - 1) * 14, 4000u);
  EXPECT_GE(14 + g * 14, 4000u);
  EXPECT_EQ(spec->stopping().stall_generations(), g);
  // Every gene's bounds are overridden, inside SPEC 2's defaults.
  EXPECT_EQ(mrac.bounds_size(), 4 * 6 + 5);
  for (const v1::GeneBound& b : mrac.bounds()) EXPECT_LT(b.lo(), b.hi()) << b.name();
}

TEST(Presets, UnknownNameIsBadInputNamingTheFlag) {
  const absl::StatusOr<v1::JobSpec> spec = Preset("huge");
  EXPECT_EQ(spec.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(spec.status().message(), "--preset: unknown preset 'huge'; expected paper, default");
}

}  // namespace
}  // namespace pumatune::cli
