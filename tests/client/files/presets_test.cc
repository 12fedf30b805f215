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

TEST(Presets, DefaultIsFourIslandsOfSeventy) {
  const absl::StatusOr<v1::JobSpec> spec = Preset("default");
  ASSERT_TRUE(spec.ok()) << spec.status();
  ExpectTableFive(*spec);
  EXPECT_EQ(spec->ga().islands(), 4u);
}

TEST(Presets, UnknownNameIsBadInputNamingTheFlag) {
  const absl::StatusOr<v1::JobSpec> spec = Preset("huge");
  EXPECT_EQ(spec.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(spec.status().message(), "--preset: unknown preset 'huge'; expected paper, default");
}

}  // namespace
}  // namespace pumatune::cli
