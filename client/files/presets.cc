#include "client/files/presets.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace pumatune::cli {
namespace {

v1::JobSpec TableFive(const std::string& name, uint32_t islands) {
  v1::JobSpec spec;
  spec.set_name(name);
  v1::MracTuning& mrac = *spec.mutable_mrac();
  mrac.set_model("puma560-akb");
  mrac.set_parameterization(v1::PARAMETERIZATION_DIAGONAL);
  mrac.set_fitness_reference(v1::FITNESS_REFERENCE_MODEL);
  v1::WeightedScenario& step = *mrac.add_scenarios();
  step.set_name("step");
  step.set_weight(1);
  step.set_actuators(v1::ACTUATOR_MODE_UNLIMITED);

  v1::GaOptions& ga = *spec.mutable_ga();
  ga.set_islands(islands);
  ga.set_population_size(70);
  ga.set_elite_count(10);
  ga.set_crossover_fraction(0.8);
  ga.mutable_mutation()->set_kind(v1::MUTATION_KIND_GAUSSIAN);
  v1::MigrationOptions& migration = *ga.mutable_migration();
  migration.set_direction(v1::MIGRATION_DIRECTION_FORWARD);
  migration.set_interval(5);
  migration.set_fraction(0.2);

  spec.set_seed(1);
  spec.mutable_stopping()->set_generations(20);
  return spec;
}

}  // namespace

std::vector<std::string> PresetNames() { return {"paper", "default"}; }

absl::StatusOr<v1::JobSpec> Preset(const std::string& name) {
  if (name == "paper") return TableFive("paper", 1);
  if (name == "default") return TableFive("default", 4);
  return absl::InvalidArgumentError(absl::StrCat("--preset: unknown preset '", name, "'; expected ",
                                                 absl::StrJoin(PresetNames(), ", ")));
}

}  // namespace pumatune::cli
